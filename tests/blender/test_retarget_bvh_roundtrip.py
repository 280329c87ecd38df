"""`gesturegen export-bvh` read back by Blender's own BVH importer (headless): per frame, the bone
directions spine→neck, shoulder→elbow and elbow→wrist of the imported armature match the clip's
vectors in the armature's body frame (up from spine→neck, left from the shoulders, rest pose).
Run: blender -b --factory-startup --python-exit-code 1 --python THIS."""
import json
import math
import os
import subprocess
import tempfile

import bpy
from mathutils import Matrix, Vector

CLI = os.environ["GESTUREGEN_CLI"]
SOURCE = os.environ.get("GESTUREGEN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
FRAMES = 40

tmp = tempfile.mkdtemp(prefix="gesturegen-blender-bvh-")
clip_path = os.path.join(tmp, "speech.clip.json")
subprocess.run(["python3", os.path.join(SOURCE, "tests", "tools", "make_test_clip.py"), clip_path,
                "--frames", str(FRAMES)], check=True)
bvh = os.path.join(tmp, "speech.bvh")
result = subprocess.run([CLI, "export-bvh", "--clip", clip_path, "--out", bvh], capture_output=True, text=True)
assert result.returncode == 0, result.stderr
with open(clip_path) as f:
    clip = json.load(f)

bpy.ops.wm.read_factory_settings(use_empty=True)
# Debian's Blender 3.4 runs on Python 3.11, which removed open()'s "U" mode that the bundled BVH
# importer still passes; give the importer module an open() without it (the file is read as is).
import builtins
import io_anim_bvh.import_bvh as bvh_importer
bvh_importer.open = lambda path, mode="r", *args, **kwargs: builtins.open(path, mode.replace("U", ""), *args, **kwargs)
bpy.ops.import_anim.bvh(filepath=bvh, frame_start=1, rotate_mode='NATIVE')
armature = next(o for o in bpy.context.scene.objects if o.type == 'ARMATURE')
action = armature.animation_data.action
assert abs(action.frame_range[1] - action.frame_range[0] - (FRAMES - 1)) < 1e-3, action.frame_range

bones = armature.data.bones
rest = {b.name: armature.matrix_world @ b.head_local for b in bones}
up = (rest["neck"] - rest["spine_01"]).normalized()
left = rest["upper_arm.L"] - rest["upper_arm.R"]
left = (left - up * up.dot(left)).normalized()
forward = left.cross(up)
# Dataset frame (left −x, up −y, forward +z) → the armature's world.
to_world = Matrix((-left, -up, forward)).transposed()

pairs = [("spine_01", "neck", 0), ("upper_arm.L", "forearm.L", 4), ("forearm.L", "hand.L", 5),
         ("upper_arm.R", "forearm.R", 7), ("forearm.R", "hand.R", 8)]
worst = 0.0
for f in range(FRAMES):
    bpy.context.scene.frame_set(1 + f)
    heads = {p.name: armature.matrix_world @ p.head for p in armature.pose.bones}
    for a, b, bone in pairs:
        got = heads[b] - heads[a]
        want = to_world @ Vector(clip["dir_vecs"][f][bone])
        worst = max(worst, math.degrees(got.angle(want)))
print(f"worst bone-direction error after Blender's BVH import: {worst:.4f} deg")
assert worst < 0.5, worst
print("ok")
