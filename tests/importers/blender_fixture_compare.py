"""Issue 20's comparison: mogra's import of Blender's glTF and FBX files against mogra's import of
the original BVH captures, and against Blender's own global joint positions.

/usr/bin/python3 blender_fixture_compare.py MOGRA FIXTURES_DIR SAMPLES_DIR WORK_DIR

FIXTURES_DIR is what scripts/make-blender-fixtures.py wrote (fixtures.json lists the files).
One `mogra import` takes every fixture file and every original capture at once (a mix of
formats, files and a folder). Each take is exported to CSV (global joint positions, metres) and
compared joint by joint, by name, on every frame that has a frame of the original at its time:
  - against the original BVH take (the BVH rigs: the armature adds no transform), and
  - against Blender's pose bone heads (every rig, the rotated one included).
Any difference over 1 mm fails. Prints one line per file with the worst error and where.
"""
import csv
import json
import os
import shutil
import subprocess
import sys

TOLERANCE_M = 1e-3


def run(*args):
    result = subprocess.run(args, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit("FAILED: %s exited %d:\n%s%s" % (" ".join(args), result.returncode,
                                                        result.stdout, result.stderr))
    return result.stdout


def read_csv(path):
    """{joint: [(x, y, z) per frame]}."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    joints = {}
    for c in range(2, len(header), 3):
        name = header[c][:-2]
        joints[name] = [(float(r[c]), float(r[c + 1]), float(r[c + 2])) for r in rows[1:]]
    return joints


def distance(a, b):
    return sum((p - q) ** 2 for p, q in zip(a, b)) ** 0.5


def main():
    mogra, fixtures_dir, samples, work = sys.argv[1:5]
    if not os.path.exists(os.path.join(fixtures_dir, "fixtures.json")):
        print("SKIPPED: no fixtures in %s (blender_fixtures_make skipped: samples missing?)"
              % fixtures_dir)
        return
    manifest = json.load(open(os.path.join(fixtures_dir, "fixtures.json")))
    fixtures = manifest["fixtures"]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    db = os.path.join(work, "compare.mogra")
    run(mogra, "init", db)
    captures = sorted({f["capture"] for f in fixtures})
    # The fixture folder (every .glb and .fbx in it) and the original captures, in one import.
    run(mogra, "--db", db, "import", fixtures_dir, *[os.path.join(samples, c) for c in captures])
    takes = json.loads(run(mogra, "--db", db, "takes", "--json"))
    by_file = {}
    for take in takes:
        by_file.setdefault(os.path.basename(take["source_path"]), []).append(take)

    def positions(take):
        out = os.path.join(work, "take-%d.csv" % take["id"])
        run(mogra, "--db", db, "export", take["ref"], "-o", out)
        return read_csv(out)

    originals = {}
    for capture in captures:
        found = by_file.get(os.path.basename(capture))
        if not found:
            raise SystemExit("FAILED: %s was not imported" % capture)
        originals[capture] = positions(found[0])

    failures = 0
    for fixture in fixtures:
        found = by_file.get(fixture["file"])
        if not found or len(found) != 1:
            print("compare: %s FAILED: expected one take, found %d" % (fixture["file"],
                                                                     len(found or [])))
            failures += 1
            continue
        take = found[0]
        fps = fixture["fps"]
        expected_format = fixture["format"]
        if take["format"] != expected_format or abs(take["fps"] - fps) > 1e-3:
            print("compare: %s FAILED: format %s at %s fps, expected %s at %d fps"
                  % (fixture["file"], take["format"], take["fps"], expected_format, fps))
            failures += 1
            continue
        mine = positions(take)
        blender = json.load(open(os.path.join(fixtures_dir, fixture["blender_positions"])))
        source_rate = 1.0 / fixture["source_frame_time"]
        # Imported frame f is at f / fps seconds; the original's frame i at i / source_rate.
        checks = []
        if not fixture["armature_transform"]:
            original = originals[fixture["capture"]]
            pairs = []
            for f in range(take["frames"]):
                i = f * source_rate / fps
                if abs(i - round(i)) < 1e-3 and round(i) < fixture["source_frames"]:
                    pairs.append((f, int(round(i))))
            checks.append(("bvh", original, pairs))
        blender_joints = {n: [row[k] for row in blender["frames"]]
                          for k, n in enumerate(blender["joints"])}
        checks.append(("blender", blender_joints,
                       [(f, f) for f in range(min(take["frames"], len(blender["frames"])))]))
        line = []
        for label, reference, pairs in checks:
            worst, where = 0.0, ""
            joints = [j for j in reference if j in mine]
            if len(joints) < len(reference) or not pairs:
                print("compare: %s FAILED: %d of %d joints, %d frames to compare (%s)"
                      % (fixture["file"], len(joints), len(reference), len(pairs), label))
                failures += 1
                continue
            for joint in joints:
                for f, i in pairs:
                    d = distance(mine[joint][f], reference[joint][i])
                    if d > worst:
                        worst, where = d, "%s frame %d" % (joint, f)
            ok = worst <= TOLERANCE_M
            failures += 0 if ok else 1
            line.append("vs %s %.4f mm over %d frames x %d joints (worst: %s)%s"
                        % (label, worst * 1e3, len(pairs), len(joints), where,
                           "" if ok else " FAILED"))
        print("compare: %s: %s" % (fixture["file"], "; ".join(line)), flush=True)
    if failures:
        raise SystemExit("FAILED: %d comparison(s) over %.1f mm" % (failures, TOLERANCE_M * 1e3))
    print("compare: OK, %d files within %.1f mm" % (len(fixtures), TOLERANCE_M * 1e3))


main()
