"""Renders frames of a retargeted glTF to PNG with Blender's Workbench engine, headless.

usage: blender -b --factory-startup --python render_retarget_poses.py -- IN.glb OUT_PREFIX FRAME...
       (GESTUREGEN_RENDER_SCALE=2 renders at twice the 480 × 640 size)
Writes OUT_PREFIX_<frame>_front.png and OUT_PREFIX_<frame>_side.png for each frame (frames in
the animation's own frame numbers, 0-based keyframe index at the scene's fps).
"""
import math
import os
import sys

import bpy
from mathutils import Vector

argv = sys.argv[sys.argv.index("--") + 1:]
path, prefix, frames = argv[0], argv[1], [int(f) for f in argv[2:]] or [0]

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path, import_shading='SMOOTH')
scene = bpy.context.scene
armature = next(o for o in scene.objects if o.type == 'ARMATURE')
action = armature.animation_data.action if armature.animation_data else None
if armature.animation_data and bpy.data.actions:
    # The retargeted animation is the last one in the file; the importer names actions after it.
    armature.animation_data.action = bpy.data.actions[-1]
    action = bpy.data.actions[-1]
print("action:", action.name if action else None, "range:", tuple(action.frame_range) if action else None)

meshes = [o for o in scene.objects if o.type == 'MESH']
lo = Vector((1e9, 1e9, 1e9))
hi = Vector((-1e9, -1e9, -1e9))
for m in meshes:
    for corner in m.bound_box:
        w = m.matrix_world @ Vector(corner)
        lo = Vector(map(min, lo, w))
        hi = Vector(map(max, hi, w))
centre = (lo + hi) / 2
height = max(hi.z - lo.z, 1e-3)

scene.render.engine = 'BLENDER_WORKBENCH'
scene.display.shading.light = 'STUDIO'
scene.display.shading.color_type = 'MATERIAL'
scale = float(os.environ.get("GESTUREGEN_RENDER_SCALE", "1"))
scene.render.resolution_x = int(480 * scale)
scene.render.resolution_y = int(640 * scale)
scene.render.film_transparent = False
scene.world = bpy.data.worlds.new("bg") if scene.world is None else scene.world

camera_data = bpy.data.cameras.new("cam")
camera_data.type = 'ORTHO'
camera_data.ortho_scale = height * 1.15
camera = bpy.data.objects.new("cam", camera_data)
scene.collection.objects.link(camera)
scene.camera = camera

# glTF +z (the character's front) is Blender −y after import.
views = {"front": Vector((0, -1, 0)), "side": Vector((1, 0, 0))}
for frame in frames:
    scene.frame_set(frame + (int(action.frame_range[0]) if action else 0))
    for name, direction in views.items():
        camera.location = centre + direction * height * 3
        camera.rotation_euler = (direction * -1).to_track_quat('-Z', 'Y').to_euler()
        scene.render.filepath = f"{prefix}_{frame:03d}_{name}.png"
        bpy.ops.render.render(write_still=True)
