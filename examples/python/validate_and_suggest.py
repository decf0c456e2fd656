"""Validate action strings against the basketball grammar, explain the invalid ones, and offer
what may come next; then check the action string of every take of a database.

    python3 examples/python/validate_and_suggest.py [DB]
"""
import pathlib
import sys

import mogra

grammar = mogra.Grammar(pathlib.Path(__file__).resolve().parents[2] / "grammars" / "basketball.mg")

for actions in ["catch dribble dribble shoot", "catch shoot dribble", "catch dribble"]:
    verdict = grammar.validate(actions)
    if verdict:
        print(f"{actions!r}: valid ({verdict.trees} parse tree(s))")
    else:
        print(f"{actions!r}: invalid at action {verdict.position}: {verdict.message}")
        prefix = actions.split()[:verdict.position]
        print(f"    after {' '.join(prefix)!r} the grammar allows: "
              f"{', '.join(grammar.suggest(prefix).next)}")

print("random plays:", *(" ".join(s) for s in grammar.sample(3, seed=4, max_length=8)), sep="\n  ")

if len(sys.argv) > 1:
    db = mogra.Database(sys.argv[1])
    valid = 0
    takes = [t for t in db.takes() if db.clips(take=t.id, status="confirmed")]
    for take in takes:
        actions = [c.symbol for c in db.clips(take=take.id, status="confirmed")]
        valid += bool(grammar.validate(actions))
    print(f"{valid} of {len(takes)} labelled take(s) have a valid action string")
