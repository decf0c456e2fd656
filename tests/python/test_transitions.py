"""Transitions: the rows of `mogra transitions --json` and the cost matrix of --matrix."""
import numpy as np
import pytest

import mogra


def test_transitions_are_the_clis(library, cli):
    db = mogra.Database(library)
    clip = db.clips(symbol="dribble", status="confirmed")[0]
    for previous, flag in [(False, []), (True, ["--prev"])]:
        mine = db.transitions(clip, k=5, previous=previous, exact=True)
        theirs = cli.json(library, "transitions", clip.ref, "--k", "5", "--exact", "--json", *flag)
        assert [r["clip"] for r in mine] == [r["clip"] for r in theirs["transitions"]]
        assert np.allclose([r["cost"] for r in mine], [r["cost"] for r in theirs["transitions"]])
    shots = db.transitions(clip, k=3, symbol="shoot")
    assert shots and all(r["symbol"] == "shoot" for r in shots)
    costs = [r["cost"] for r in db.transitions(clip, k=8)]
    assert costs == sorted(costs)


def test_cost_matrix(library):
    db = mogra.Database(library)
    costs, clips = db.cost_matrix(symbol="dribble")
    assert costs.dtype == np.float32 and costs.shape == (len(clips), len(clips))
    assert len(clips) == len(db.clips(symbol="dribble"))
    assert np.isfinite(costs).all() and (costs >= 0).all()
    # A dribble's best successor by the matrix is the index's best dribble.
    first = db.clip(clips[0])
    best = db.transitions(first, k=1, symbol="dribble", exact=True)[0]
    row = costs[0].copy()
    row[0] = np.inf if best["clip"] != clips[0] else row[0]
    assert clips[int(np.argmin(row))] == best["clip"]
    with pytest.raises(mogra.NotFoundError, match="no indexed clip has the symbol"):
        db.cost_matrix(symbol="no-such-symbol")
    with pytest.raises(mogra.NotFoundError):
        db.transitions(99999)
