"""Imports a .bvh into Blender and checks the armature and the action length.

blender -b --factory-startup --python blender_import_bvh.py -- FILE.bvh JOINTS FRAMES FPS
"""
import builtins
import os
import sys

import bpy

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_check_common  # noqa: E402  (needs the path above)

_builtin_open = builtins.open


def _open_without_universal_newlines(file, mode="r", *args, **kwargs):
    # Blender 3.4's BVH importer opens files with mode 'rU', which Python 3.11 rejects.
    if isinstance(mode, str) and "U" in mode:
        mode = mode.replace("U", "") or "r"
    return _builtin_open(file, mode, *args, **kwargs)


def import_bvh(path):
    builtins.open = _open_without_universal_newlines
    try:
        # The scene takes the file's frame rate, so one BVH frame is one Blender frame.
        result = bpy.ops.import_anim.bvh(filepath=path, update_scene_fps=True,
                                         use_fps_scale=False)
    finally:
        builtins.open = _builtin_open
    if "FINISHED" not in result:
        raise AssertionError("import_anim.bvh returned %s" % result)


blender_check_common.run(import_bvh)
