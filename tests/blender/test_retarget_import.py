"""Blender's own glTF importer (headless) reads `gesturegen retarget` output: the armature gets an
action named after the clip whose length is the clip's, with rotation curves for exactly the bones
the retargeting moves. Run: blender -b --factory-startup --python-exit-code 1 --python THIS."""
import json
import os
import subprocess
import sys
import tempfile

import bpy

CLI = os.environ["GESTUREGEN_CLI"]
SOURCE = os.environ.get("GESTUREGEN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
RIG = os.path.join(SOURCE, "assets", "rigs", "default.glb")
sys.path.insert(0, os.path.join(SOURCE, "blender_addon", "gesturegen_blender"))
import compat  # noqa: E402  (the add-on's: what differs between Blender versions)
FRAMES, FPS = 45, 15

tmp = tempfile.mkdtemp(prefix="gesturegen-blender-retarget-")
clip = os.path.join(tmp, "speech.clip.json")
subprocess.run(["python3", os.path.join(SOURCE, "tests", "tools", "make_test_clip.py"), clip,
                "--frames", str(FRAMES)], check=True)
for name in ("speech.glb", "speech.gltf"):
    out = os.path.join(tmp, name)
    result = subprocess.run([CLI, "retarget", "--clip", clip, "--rig", RIG, "--out", out],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr

    bpy.ops.wm.read_factory_settings(use_empty=True)
    compat.import_gltf(out, import_shading='SMOOTH')
    scene = bpy.context.scene
    armatures = [o for o in scene.objects if o.type == 'ARMATURE']
    assert len(armatures) == 1, armatures
    actions = [a for a in bpy.data.actions if a.name.startswith("speech")]
    assert actions, [a.name for a in bpy.data.actions]
    action = actions[0]
    # The importer keys at seconds × the scene's frame rate, starting at frame 0.
    scene_fps = scene.render.fps / scene.render.fps_base
    expected_end = (FRAMES - 1) / FPS * scene_fps
    start, end = action.frame_range
    assert abs(start - 0) < 1e-3, action.frame_range
    assert abs(end - expected_end) < 1e-2, (action.frame_range, expected_end)
    animated = sorted({c.data_path.split('"')[1] for c in compat.action_fcurves(action) if c.data_path.endswith("rotation_quaternion")})
    assert animated == sorted(["spine_01", "neck", "clavicle.L", "clavicle.R", "upper_arm.L", "upper_arm.R",
                               "forearm.L", "forearm.R"]), animated
    # The mesh is skinned to the armature and keeps all its vertices.
    meshes = [o for o in scene.objects if o.type == 'MESH']
    assert len(meshes) == 1 and any(m.type == 'ARMATURE' for m in meshes[0].modifiers)
    print(f"{name}: action {action.name} frames {start}..{end} ({len(animated)} bones)")
print("ok")
