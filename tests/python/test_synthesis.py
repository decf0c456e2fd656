"""Synthesis: Database.synthesize gives the scene `mogra synth` gives for the same seed and
iterations, with the players' motions and the ball as arrays."""
import json
import pathlib

import numpy as np
import pytest

import mogra

ROOT = pathlib.Path(__file__).resolve().parents[2]
PASS_AND_SHOOT = ROOT / "examples" / "diagrams" / "pass_and_shoot.json"


@pytest.fixture(scope="module")
def scene(library):
    db = mogra.Database(library)
    # A fixed iteration count and no time limit: the run is deterministic for (seed, chains).
    return db.synthesize(PASS_AND_SHOOT, seed=3, chains=2, iterations=150, time_limit=0)


def test_players_and_ball_are_arrays(scene):
    diagram = json.loads(PASS_AND_SHOOT.read_text())
    assert [p["id"] for p in scene.players] == [p["id"] for p in diagram["players"]]
    joints = len(scene.joint_names)
    for player in scene.players:
        assert player["actions"], player["id"]
        positions = player["positions"]
        assert positions.dtype == np.float32 and positions.shape == (scene.frames, joints, 3)
        assert np.isfinite(positions).all()
        # On the court floor: the root stays between 0.5 m and 1.5 m up.
        assert 0.5 < float(np.median(positions[:, 0, 1])) < 1.5
    ball = scene.ball
    assert ball["positions"].shape == (scene.frames, 3) and ball["holder"].shape == (scene.frames,)
    assert (ball["holder"] >= -1).all() and (ball["holder"] < len(scene.players)).all()
    assert 0 < scene.frame_time < 0.1


def test_report_and_files(scene, tmp_path):
    report = scene.report
    assert report["scene_frames"] == scene.frames
    assert [p["id"] for p in report["players"]] == [p["id"] for p in scene.players]
    assert [p["actions"] for p in report["players"]] == [p["actions"] for p in scene.players]
    scene.save(tmp_path / "out")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == sorted(scene.files)
    assert (tmp_path / "out" / "state.json").read_bytes() == scene.file("state.json")
    with pytest.raises(mogra.NotFoundError):
        scene.file("nothing.txt")


def test_the_same_scene_as_the_cli(scene, library, cli, tmp_path):
    cli(library, "synth", PASS_AND_SHOOT, "-o", tmp_path / "cli", "--seed", "3", "--chains", "2",
        "--iterations", "150", "--time-limit", "0")
    scene.save(tmp_path / "py")
    for name in ["state.json", "scene.glb"] + [f"{p['id']}.bvh" for p in scene.players]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_bad_diagrams_say_where(library):
    db = mogra.Database(library)
    with pytest.raises(mogra.InvalidInputError, match="/elements"):
        db.synthesize({"name": "x", "court": {"rim": [0, 0]},
                       "players": [{"id": "A1", "team": "offense", "start": [0, 7]}],
                       "elements": [{"type": "fly"}]}, iterations=1)
    with pytest.raises(mogra.InvalidInputError, match="missing required key \"court\""):
        db.synthesize({"name": "x"}, iterations=1)
    with pytest.raises(mogra.Error):
        db.synthesize(ROOT / "no-such-diagram.json")
