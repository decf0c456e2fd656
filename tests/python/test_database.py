"""Database, import and takes: the same rows and the same frames as the CLI."""
import csv
import io

import numpy as np
import pytest

import mogra


def test_init_import_and_report(tmp_path, samples, cli):
    db = mogra.init(tmp_path / "new.mogra", who="ana")
    assert db.who == "ana"
    assert db.path.endswith("new.mogra")
    seen = []
    report = db.import_files([samples / "cmu" / "06_14.bvh", samples / "cmu" / "102_09.bvh"],
                             session="s1", performer="Ana", progress=seen.append)
    assert report["imported"] == 2 and report["failed"] == 0
    assert [f["outcome"] for f in report["files"]] == ["imported", "imported"]
    assert all(f["takes"][0].startswith("take:") for f in report["files"])
    assert seen and seen[-1]["files_done"] == seen[-1]["files_total"] == 2
    # Importing again changes nothing, as the CLI's import does.
    again = db.import_files(samples / "cmu" / "06_14.bvh", progress=None)
    assert again["unchanged"] == 1 and again["imported"] == 0
    # The CLI sees what Python imported.
    rows = cli.json(db.path, "takes", "--json")
    assert [t.to_dict() for t in db.takes()] == rows
    assert [t.session for t in db.takes()] == ["s1", "s1"]
    assert [t.name for t in db.takes(performer="Ana")] == [r["name"] for r in rows]
    # The listing's filters are the CLI's.
    assert [t.status for t in db.takes()] == ["unlabelled", "unlabelled"]
    assert [t.name for t in db.takes(search="102")] == ["102_09"]
    assert [t.name for t in db.takes(sort="-frames")] == [r["name"] for r in
                                                           cli.json(db.path, "takes", "--json",
                                                                    "--sort", "-frames")]
    assert db.take(rows[0]["ref"]).to_dict() == rows[0]
    with pytest.raises(mogra.InvalidInputError, match="sort"):
        db.takes(sort="colour")


def test_errors_are_exceptions_with_the_cli_message(tmp_path, samples):
    with pytest.raises(mogra.NotFoundError) as missing:
        mogra.Database(tmp_path / "nothing")
    assert "nothing" in str(missing.value)
    db = mogra.init(tmp_path / "e.mogra")
    with pytest.raises(mogra.AlreadyExistsError):
        mogra.init(tmp_path / "e.mogra")
    with pytest.raises(mogra.NotFoundError):
        db.take(99)
    with pytest.raises(mogra.InvalidInputError, match="expected take:<id>"):
        db.take("clip:3")
    assert issubclass(mogra.ConflictError, mogra.Error)
    # A file that is not BVH fails in the report, with its location, and imports nothing.
    bad = tmp_path / "bad.bvh"
    bad.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n")
    report = db.import_files(bad, progress=None)
    assert report["failed"] == 1 and report["imported"] == 0
    assert "bad.bvh:5:1: expected an OFFSET value" in report["files"][0]["error"]
    assert db.takes() == []


def test_a_progress_callback_that_raises_stops_the_import(tmp_path, samples):
    db = mogra.init(tmp_path / "p.mogra")

    def fail(state):
        raise RuntimeError("stop here")

    files = sorted(samples.rglob("*.bvh"))
    with pytest.raises(RuntimeError, match="stop here"):
        db.import_files(samples, progress=fail)
    # It stopped at the first batch boundary: what that batch prepared is in, nothing after it.
    assert len(db.takes()) < len(files)


@pytest.fixture(scope="module")
def two_takes(tmp_path_factory, samples):
    db = mogra.init(tmp_path_factory.mktemp("takes") / "t.mogra")
    db.import_files([samples / "cmu" / "06_14.bvh", samples / "bandai1"], progress=None)
    return db


def test_channels_and_ranges(two_takes):
    take = two_takes.takes()[0]
    skeleton = take.skeleton
    full = take.channels()
    assert full.dtype == np.float32 and full.shape == (take.frames, skeleton.channel_count)
    assert len(take) == take.frames
    assert np.array_equal(take.channels(10, 25), full[10:25])
    assert np.array_equal(take.channels(first=take.frames - 1), full[-1:])
    assert len(skeleton.channels) == skeleton.channel_count
    assert skeleton.channels[0].endswith("position")
    assert skeleton.channel_joints.shape == (skeleton.channel_count,)
    with pytest.raises(mogra.InvalidInputError, match=r"expected 0 <= first < end"):
        take.channels(5, 5)
    with pytest.raises(mogra.InvalidInputError):
        take.channels(0, take.frames + 1)


def test_skeleton(two_takes):
    skeleton = two_takes.takes()[0].skeleton
    assert skeleton.parents[0] == -1
    assert all(skeleton.parents[j] < j for j in range(1, skeleton.joint_count))
    assert skeleton.offsets.shape == (skeleton.joint_count, 3)
    assert skeleton.index(skeleton.names[3]) == 3 and skeleton.index("no such joint") == -1


def test_positions_are_the_csv_export(two_takes, cli, tmp_path):
    for take in two_takes.takes()[:3]:
        out = tmp_path / f"{take.id}.csv"
        cli(two_takes.path, "export", take.ref, "--format", "csv", "--frames", "5:40", "-o", out)
        rows = list(csv.reader(io.StringIO(out.read_text())))
        exported = np.array([[float(v) for v in r[2:]] for r in rows[1:]], dtype=np.float32)
        positions = take.positions(5, 40)
        assert positions.shape == (35, take.skeleton.joint_count, 3)
        # The CSV prints each float's shortest round-trip text: the same values exactly.
        assert np.array_equal(positions.reshape(35, -1), exported)


def test_exports_match_the_cli(two_takes, cli, tmp_path):
    take = two_takes.takes()[0]
    take.export(tmp_path / "py.bvh", first=0, end=30)
    cli(two_takes.path, "export", take.ref, "--frames", "0:30", "-o", tmp_path / "cli.bvh")
    assert (tmp_path / "py.bvh").read_bytes() == (tmp_path / "cli.bvh").read_bytes()
    take.export(tmp_path / "py.glb")
    assert (tmp_path / "py.glb").read_bytes()[:4] == b"glTF"
    with pytest.raises(mogra.InvalidInputError, match="format"):
        take.export(tmp_path / "take.txt")
