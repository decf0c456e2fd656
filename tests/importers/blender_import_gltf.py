"""Imports a .glb into Blender and checks the armature and the action length.

blender -b --factory-startup --python blender_import_gltf.py -- FILE.glb JOINTS FRAMES FPS
"""
import os
import sys

import bpy

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_check_common  # noqa: E402  (needs the path above)


def _restore_numpy_bool():
    try:
        import numpy
    except ImportError:
        raise AssertionError("Blender's glTF importer needs NumPy in Blender's Python "
                             "(Debian: apt-get install python3-numpy)") from None
    # Blender 3.4's glTF importer uses np.bool, an alias NumPy 1.24 removed; it meant bool.
    if "bool" not in numpy.__dict__:
        numpy.bool = bool


def import_gltf(path):
    _restore_numpy_bool()
    result = bpy.ops.import_scene.gltf(filepath=path)
    if "FINISHED" not in result:
        raise AssertionError("import_scene.gltf returned %s" % result)


blender_check_common.run(import_gltf)
