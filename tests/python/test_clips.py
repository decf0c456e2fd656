"""Clips: the filters of `mogra query`, their frames, events and relations, and labelling with
the CLI's annotation log, version checks and undo."""
import numpy as np
import pytest

import mogra


def query_ids(cli, db, *filters):
    return [c["id"] for c in cli.json(db, "query", "--json", *filters)]


def test_clips_are_the_query(library, cli):
    db = mogra.Database(library)
    every = db.clips()
    assert [c.to_dict() for c in every] == cli.json(library, "query", "--json")
    for args, kwargs in [(("--symbol", "dribble"), {"symbol": "dribble"}),
                         (("--status", "confirmed"), {"status": "confirmed"}),
                         (("--has-event", "catch"), {"event": "catch"}),
                         (("--related", "pass->catch"), {"related": "pass->catch"}),
                         (("--take", "take:3"), {"take": "take:3"}),
                         (("--min-frames", "40", "--max-frames", "80"),
                          {"min_frames": 40, "max_frames": 80})]:
        assert [c.id for c in db.clips(**kwargs)] == query_ids(cli, library, *args), kwargs
    assert db.clips(symbol="dribble"), "the curated library has dribbles"


def test_clip_frames_are_its_takes(library):
    db = mogra.Database(library)
    clip = db.clips(symbol="dribble", status="confirmed")[0]
    take = clip.take()
    assert take.id == clip.take_id
    assert np.array_equal(clip.channels(), take.channels()[clip.first:clip.end])
    assert np.array_equal(clip.positions(), take.positions(clip.first, clip.end))
    assert len(clip) == clip.frames == clip.end - clip.first
    assert clip.ref == f"clip:{clip.id}" and db.clip(clip.ref).to_dict() == clip.to_dict()


def test_events_and_relations_carry_dt_and_the_partner_pose(library, cli):
    db = mogra.Database(library)
    passes = db.clips(related="pass->catch")
    assert passes
    relations = passes[0].relations()
    assert relations and {"dt", "rel_x", "rel_z", "rel_heading"} <= set(relations[0])
    events = passes[0].events()
    assert all(passes[0].first <= e["frame"] < passes[0].end for e in events)
    listed = cli.json(library, "event", "list", f"take:{passes[0].take_id}", "--json")
    assert events == [e for e in listed if passes[0].first <= e["frame"] < passes[0].end]
    assert db.clips(event="catch"), "the curated library has catch events"


def test_labelling_is_logged_checked_and_undone(tmp_path, samples, cli):
    db = mogra.init(tmp_path / "l.mogra", who="ana")
    db.import_files(samples / "cmu" / "06_14.bvh", progress=None)
    clip = db.add_clip("take:1", 10, 50, "walk")
    assert (clip.status, clip.symbol, clip.row_version) == ("proposed", "walk", 1)
    relabelled = db.label(clip, "dribble")
    assert relabelled.symbol == "dribble" and relabelled.row_version == 2
    # `clip` still says version 1: an edit based on it is refused, nothing changes.
    with pytest.raises(mogra.ConflictError):
        db.label(clip, "pass")
    assert db.clip(clip.id).symbol == "dribble"
    confirmed = db.confirm(relabelled)
    assert confirmed["newly_confirmed"] == 1 and confirmed["clips"][0].status == "confirmed"
    assert db.confirm([confirmed["clips"][0]])["newly_confirmed"] == 0
    # The CLI's log has Python's edits, by Python's author; undo reverts the last one.
    log = cli.json(db.path, "log", "--json")
    assert {entry["who"] for entry in log} == {"ana"}
    undone = db.undo()
    assert undone["who"] == "ana" and db.clip(clip.id).status == "proposed"
    with pytest.raises(mogra.InvalidInputError):
        db.add_clip(1, 50, 10, "walk")
    cli(db.path, "check")


def test_confirm_above_revision_and_clip_export(tmp_path, samples, cli):
    db = mogra.init(tmp_path / "c.mogra", who="ana")
    db.import_files(samples / "cmu" / "06_14.bvh", progress=None)
    before = db.revision
    cli(db.path, "segment", "--all", "--method", "contacts")
    assert db.revision != before, "the catalog revision moves with the clips"
    proposed = db.clips(status="proposed")
    assert proposed and all(c.origin for c in proposed)
    confident = [c for c in proposed if (c.confidence or 0) >= 0.5]
    assert db.confirm_above(0.5) == len(confident)
    assert len(db.clips(status="confirmed")) == len(confident)
    clip = proposed[0]
    clip.export(tmp_path / "clip.csv")
    cli(db.path, "export", clip.ref, "--format", "csv", "-o", tmp_path / "cli.csv")
    assert (tmp_path / "clip.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    with pytest.raises(mogra.InvalidInputError, match="expected clip:<id>"):
        db.clip("take:1")


def test_propagate_and_tracks(tmp_path, samples, cli):
    db = mogra.init(tmp_path / "p.mogra", who="ana")
    bandai = samples / "bandai1"
    files = sorted(bandai.glob("dataset-1_walk*_00*.bvh"))[:6] + \
        sorted(bandai.glob("dataset-1_run*_00*.bvh"))[:6]
    db.import_files(files, progress=None)
    cli(db.path, "segment", "--all", "--method", "contacts")
    with pytest.raises(mogra.InvalidInputError, match="no confirmed clips to learn from"):
        db.propagate()
    proposed = db.clips(status="proposed")
    for prefix, symbol in [("dataset-1_walk", "walk"), ("dataset-1_run", "run")]:
        for clip in [c for c in proposed if c.take().name.startswith(prefix)][:2]:
            db.label(clip, symbol, confirm=True)
    report = db.propagate(k=3)
    assert report["confirmed"] == 4 and report["clips"] == len(proposed)
    assert report["relabelled"] > 0 and report["changed"] >= report["relabelled"]
    # Relabelled proposals take a confirmed clip's symbol.
    symbols = {db.clip(ref).symbol for ref in report["changed_clips"]}
    assert symbols & {"walk", "run"}
    log = cli.json(db.path, "log", "--json")
    assert log[0]["command"].startswith("label --propagate") and log[0]["who"] == "ana"
    assert db.propagate(k=3)["changed"] == 0, "a second propagation changes nothing"
    # A second annotator's track: its own clips, the first's untouched.
    bob = mogra.Database(db.path, who="bob", track="bob")
    assert bob.track == "bob" and db.track == "default"
    assert bob.clips() == []
    bob.add_clip(1, 0, 30, "walk")
    assert len(bob.clips()) == 1 and len(db.clips()) == len(proposed)
    with pytest.raises(mogra.InvalidInputError):
        mogra.Database(db.path, track="two words")
    cli(db.path, "check")
