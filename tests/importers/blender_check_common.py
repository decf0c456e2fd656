"""Shared by the Blender import checks (blender_import_gltf.py, blender_import_bvh.py).

Runs inside Blender: blender -b --factory-startup --python SCRIPT -- FILE JOINTS FRAMES FPS
"""
import sys

import bpy


def arguments():
    """(path, expected joints, expected frames, take fps) from the arguments after '--'."""
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) != 4:
        raise SystemExit("usage: blender -b --python SCRIPT -- FILE JOINTS FRAMES FPS")
    return argv[0], int(argv[1]), int(argv[2]), float(argv[3])


def report(message):
    # blender_check.cmake keeps only the lines starting with "check:".
    print("check: " + message, flush=True)


def only_armature():
    armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
    if len(armatures) != 1:
        raise AssertionError("expected one armature, found %d" % len(armatures))
    return armatures[0]


def action_frame_span():
    """(first, last) keyframe over every imported action."""
    actions = list(bpy.data.actions)
    if not actions:
        raise AssertionError("no action was imported")
    first = min(action.frame_range[0] for action in actions)
    last = max(action.frame_range[1] for action in actions)
    return first, last


def check_import(joints, frames, fps):
    """Bone count and animation length of what was just imported; raises on a mismatch."""
    armature = only_armature()
    bones = len(armature.data.bones)
    first, last = action_frame_span()
    scene = bpy.context.scene
    scene_fps = scene.render.fps / scene.render.fps_base
    # Keys sit at frame f * scene_fps / fps: the last one is (frames - 1) / fps seconds in.
    expected_span = (frames - 1) / fps * scene_fps
    span = last - first
    report("bones=%d (expected %d)" % (bones, joints))
    report("action frames %g..%g span=%g, expected span %.3f "
           "(%d frames at %g fps, scene at %g fps)"
           % (first, last, span, expected_span, frames, fps, scene_fps))
    if bones != joints:
        raise AssertionError("bone count %d != joint count %d" % (bones, joints))
    if abs(span - expected_span) > 1.0:
        raise AssertionError("action spans %g frames, expected %.3f" % (span, expected_span))


def run(import_file):
    """Calls import_file(path), checks it, and exits non-zero on any failure.

    Blender exits 0 after a script raises, so the exit status is set here explicitly.
    """
    try:
        path, joints, frames, fps = arguments()
        report("importing " + path)
        import_file(path)
        check_import(joints, frames, fps)
        report("OK")
    except BaseException as error:  # SystemExit too: Blender would swallow its status
        report("FAILED: %s: %s" % (type(error).__name__, error))
        sys.stdout.flush()
        sys.exit(1)
    sys.exit(0)
