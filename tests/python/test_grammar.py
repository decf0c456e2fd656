"""Grammar: the verdicts and diagnostics of `mogra validate` and `mogra suggest`."""
import json
import pathlib

import pytest

import mogra

GRAMMAR = pathlib.Path(__file__).resolve().parents[2] / "grammars" / "basketball.mg"


@pytest.fixture(scope="module")
def grammar():
    return mogra.Grammar(GRAMMAR)


def cli_validate(cli, actions):
    run = cli("-", "validate", "--grammar", GRAMMAR, "--json", *actions, check=False)
    return json.loads(run.stdout)


@pytest.mark.parametrize("actions", [
    ["catch", "dribble", "dribble", "shoot"],
    ["catch", "shoot", "dribble"],
    ["catch", "fly"],
    ["catch", "dribble"],
    [],
])
def test_validate_agrees_with_the_cli(grammar, cli, actions):
    mine = grammar.validate(actions)
    theirs = cli_validate(cli, actions)
    assert bool(mine) == mine.valid == theirs["valid"]
    assert mine.actions == actions
    if not mine.valid:
        assert mine.message == theirs["message"]
        assert mine.position == theirs["position"]
        assert mine.end_expected == theirs["end_expected"]
        assert mine.unknown_symbol == theirs["unknown_symbol"]
        assert mine.expected == [e if isinstance(e, str) else e["name"] for e in theirs["expected"]]
    else:
        assert mine.tree and mine.trees == theirs["trees"]


def test_strings_and_starts(grammar):
    assert grammar.validate("catch dribble, dribble shoot")
    assert "dribble" in grammar.terminals and grammar.starts
    with pytest.raises(mogra.InvalidInputError, match="is not a start symbol of the grammar"):
        grammar.validate(["catch"], start="NoSuchSymbol")
    with pytest.raises(mogra.Error):
        mogra.Grammar("/no/such/file.mg")


def test_suggest(grammar, cli):
    s = grammar.suggest(["catch", "dribble"])
    theirs = json.loads(cli("-", "suggest", "--grammar", GRAMMAR, "--json", "catch",
                            "dribble").stdout)
    assert s.prefix_valid and s.complete == theirs["complete"]
    assert s.next == [e if isinstance(e, str) else e["name"] for e in theirs["next"]]
    bad = grammar.suggest(["fly"])
    assert not bad.prefix_valid and bad.message


def test_sample_is_seeded_and_valid(grammar):
    strings = grammar.sample(20, seed=7, max_length=12)
    assert strings == grammar.sample(20, seed=7, max_length=12)
    assert strings != grammar.sample(20, seed=8, max_length=12)
    assert all(1 <= len(s) <= 12 and grammar.validate(s) for s in strings)
