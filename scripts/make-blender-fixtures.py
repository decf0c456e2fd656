"""Makes the glTF and FBX test files of issue 20 with Blender, from the shared BVH captures.

blender -b --factory-startup --python scripts/make-blender-fixtures.py -- OUT_DIR SAMPLES_DIR

For each capture below (one per skeleton kind: CMU, Bandai Namco, CMU's 3ds Max conversion),
Blender's BVH importer reads its first seconds (a trimmed copy in a temporary folder) at each
frame rate of RATES, and Blender's glTF and FBX exporters write OUT_DIR/<name>-<fps>.glb and
.fbx. One more rig keeps a rotation and scale on its armature object ("Apply rotation" not done),
so its bones' rest rotations are not the BVH's; one FBX is written Z up. For every file,
OUT_DIR/<file>.json holds Blender's own global joint positions (pose bone heads, glTF's axes:
Y up, metres) at each exported frame; OUT_DIR/fixtures.json lists the files with what made them.
Nothing is written into the repository and the captures are never copied into it.

Blender 3.4 on Debian 12 needs two shims: its BVH importer opens files with mode 'rU', which
Python 3.11 refuses, and its glTF exporter uses numpy.bool, which NumPy 1.24 removed.
"""
import builtins
import json
import math
import os
import sys
import tempfile
import time

import bpy

sys.dont_write_bytecode = True

# (name, capture, metres per BVH unit as mogra detects it, seconds kept)
CAPTURES = [
    ("cmu", "cmu/06_03.bvh", 0.0254 / 0.45, 2.0),
    ("bandai", "bandai1/dataset-1_walk_normal_001.bvh", 0.01, 4.0),
    ("max", "cmu-3dsmax/131_01.bvh", 0.0254 / 0.45, 2.0),
]
RATES = [30, 120]

_builtin_open = builtins.open


def _open_without_universal_newlines(file, mode="r", *args, **kwargs):
    if isinstance(mode, str) and "U" in mode:
        mode = mode.replace("U", "") or "r"
    return _builtin_open(file, mode, *args, **kwargs)


def restore_numpy_bool():
    import numpy
    if "bool" not in numpy.__dict__:
        numpy.bool = bool


def trimmed_bvh(path, seconds, folder):
    """A copy of the BVH with its first `seconds`; returns (path, frames, frame time)."""
    with _builtin_open(path, "r", newline=None) as f:
        lines = f.read().split("\n")
    motion = next(i for i, l in enumerate(lines) if l.strip().upper() == "MOTION")
    frame_time_line = next(i for i in range(motion, len(lines))
                           if lines[i].strip().lower().startswith("frame time"))
    frame_time = float(lines[frame_time_line].split(":")[1])
    rows = [l for l in lines[frame_time_line + 1:] if l.strip()]
    keep = min(len(rows), int(round(seconds / frame_time)))
    out = os.path.join(folder, os.path.basename(path))
    with _builtin_open(out, "w") as f:
        f.write("\n".join(lines[:motion]) + "\nMOTION\nFrames: %d\nFrame Time: %s\n"
                % (keep, lines[frame_time_line].split(":")[1].strip()))
        f.write("\n".join(rows[:keep]) + "\n")
    return out, keep, frame_time


def import_capture(path, scale, fps):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = fps
    scene.render.fps_base = 1.0
    builtins.open = _open_without_universal_newlines
    try:
        # Keys land at 1 + i * fps * frame_time: every frame of the file at the scene's rate.
        result = bpy.ops.import_anim.bvh(filepath=path, global_scale=scale, use_fps_scale=True,
                                         update_scene_fps=False, update_scene_duration=True)
    finally:
        builtins.open = _builtin_open
    if "FINISHED" not in result:
        raise RuntimeError("import_anim.bvh returned %s" % result)
    armature = next(o for o in bpy.data.objects if o.type == "ARMATURE")
    return scene, armature


def blender_positions(scene, armature):
    """Pose bone heads at every scene frame, glTF axes (x, z, -y), metres."""
    names = [b.name for b in armature.pose.bones]
    frames = []
    for frame in range(scene.frame_start, scene.frame_end + 1):
        scene.frame_set(frame)
        row = []
        for bone in armature.pose.bones:
            p = armature.matrix_world @ bone.head
            row.append([round(p.x, 7), round(p.z, 7), round(-p.y, 7)])
        frames.append(row)
    return names, frames


def export(scene, armature, path, kind, axis_up="Y", axis_forward="-Z"):
    if kind == "glb":
        restore_numpy_bool()
        bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", export_animations=True,
                                  export_frame_range=True, export_force_sampling=True,
                                  export_current_frame=False, export_apply=False)
    else:
        bpy.ops.export_scene.fbx(filepath=path, object_types={"ARMATURE"}, add_leaf_bones=False,
                                 bake_anim=True, bake_anim_use_all_actions=False,
                                 bake_anim_use_nla_strips=False, bake_anim_step=1.0,
                                 bake_anim_simplify_factor=0.0,
                                 bake_anim_force_startend_keying=True,
                                 axis_up=axis_up, axis_forward=axis_forward)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) != 2:
        raise SystemExit("usage: blender -b --python make-blender-fixtures.py -- OUT SAMPLES")
    out_dir, samples = argv
    os.makedirs(out_dir, exist_ok=True)
    started = time.time()
    manifest = []
    jobs = []
    for name, capture, scale, seconds in CAPTURES:
        for fps in RATES:
            jobs.append((name, capture, scale, seconds, fps, None))
    # The rig with non-uniform rest rotations: the armature object keeps a rotation and a scale.
    jobs.append(("cmu-rotated", "cmu/06_03.bvh", 0.0254 / 0.45, 2.0, 30,
                 ((0.3, -0.5, 1.1), 1.25)))
    with tempfile.TemporaryDirectory() as folder:
        for name, capture, scale, seconds, fps, transform in jobs:
            source = os.path.join(samples, capture)
            trimmed, frames, frame_time = trimmed_bvh(source, seconds, folder)
            scene, armature = import_capture(trimmed, scale, fps)
            # Exactly the frames that carry keys' times: 1 .. 1 + (frames - 1) * fps * frame_time.
            scene.frame_start = 1
            scene.frame_end = 1 + int(math.floor((frames - 1) * fps * frame_time + 1e-3))
            if transform:
                armature.rotation_mode = "XYZ"
                armature.rotation_euler = transform[0]
                armature.scale = (transform[1],) * 3
            names, positions = blender_positions(scene, armature)
            kinds = [("glb", "Y", "-Z"), ("fbx", "Y", "-Z")]
            if name == "max" and fps == 30:
                kinds.append(("fbx-zup", "Z", "Y"))
            for kind, up, forward in kinds:
                stem = "%s-%d%s" % (name, fps, "-zup" if kind == "fbx-zup" else "")
                file = stem + (".glb" if kind == "glb" else ".fbx")
                path = os.path.join(out_dir, file)
                export(scene, armature, path, kind[:3], up, forward)
                with _builtin_open(path + ".json", "w") as f:
                    json.dump({"joints": names, "frames": positions}, f)
                manifest.append({
                    "file": file, "format": kind[:3], "capture": capture, "skeleton": name,
                    "metres_per_unit": scale, "source_frames": frames,
                    "source_frame_time": frame_time, "fps": fps,
                    "exported_frames": len(positions), "armature_transform": bool(transform),
                    "blender_positions": file + ".json"})
                print("fixture: %s (%d frames at %d fps from %s)" % (file, len(positions), fps,
                                                                   capture), flush=True)
    with _builtin_open(os.path.join(out_dir, "fixtures.json"), "w") as f:
        json.dump({"fixtures": manifest, "seconds": time.time() - started}, f, indent=1)
    print("fixtures: %d files in %.1f s" % (len(manifest), time.time() - started), flush=True)


try:
    main()
except BaseException as error:  # Blender exits 0 after a script raises: say so and exit 1
    print("fixtures: FAILED: %s: %s" % (type(error).__name__, error), flush=True)
    sys.stdout.flush()
    os._exit(1)
sys.stdout.flush()
os._exit(0)
