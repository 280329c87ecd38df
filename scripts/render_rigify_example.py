"""Renders docs/blender_addon_rigify.png: a Rigify character as a new user makes one — Blender's
human metarig (its face bones removed: Blender 3.4's legacy face rig does not generate headless),
Generate Rig, a body skinned to it with automatic weights — animated by the add-on's Generate
through its FK controls, three frames side by side.

  PYTHONPATH=build/python blender -b --factory-startup --python scripts/render_rigify_example.py -- OUT.png

The body is a Skin-modifier mannequin grown along the deform bones (radii in metres below), so
the picture needs no third-party asset. The clip is tests/tools/make_test_clip.py's gesture clip."""
import os
import subprocess
import sys
import tempfile

import bpy
from mathutils import Vector

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, os.path.join(ROOT, "blender_addon"))
out = sys.argv[sys.argv.index("--") + 1] if "--" in sys.argv else os.path.join(ROOT, "docs", "blender_addon_rigify.png")

# Radius (m) of the body around each deform bone's head and tail.
BODY = {"DEF-spine": (0.13, 0.12), "DEF-spine.001": (0.12, 0.115), "DEF-spine.002": (0.115, 0.13),
        "DEF-spine.003": (0.13, 0.1), "DEF-spine.004": (0.05, 0.045), "DEF-spine.005": (0.045, 0.05),
        "DEF-spine.006": (0.09, 0.08)}
for side in ("L", "R"):
    BODY.update({f"DEF-shoulder.{side}": (0.06, 0.055), f"DEF-upper_arm.{side}": (0.05, 0.045),
                 f"DEF-upper_arm.{side}.001": (0.045, 0.04), f"DEF-forearm.{side}": (0.04, 0.035),
                 f"DEF-forearm.{side}.001": (0.035, 0.03), f"DEF-hand.{side}": (0.03, 0.025),
                 f"DEF-thigh.{side}": (0.085, 0.07), f"DEF-thigh.{side}.001": (0.07, 0.055),
                 f"DEF-shin.{side}": (0.055, 0.045), f"DEF-shin.{side}.001": (0.045, 0.04),
                 f"DEF-foot.{side}": (0.04, 0.03)})


def generated_rig():
    bpy.ops.preferences.addon_enable(module="rigify")
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    bpy.ops.object.armature_human_metarig_add()
    metarig = bpy.context.active_object
    bpy.ops.object.mode_set(mode="EDIT")
    face = metarig.data.edit_bones.get("face")
    if face is not None:
        for bone in [face] + list(face.children_recursive):
            metarig.data.edit_bones.remove(bone)
    bpy.ops.object.mode_set(mode="OBJECT")
    bpy.ops.pose.rigify_generate()
    rig = bpy.context.active_object
    bpy.data.objects.remove(metarig)
    return rig


def mannequin(rig):
    """A Skin-modifier body along the deform bones, bound with automatic (heat) weights."""
    verts, edges, radii, index = [], [], [], {}

    def vertex(point, radius):
        key = tuple(round(c, 4) for c in point)
        if key not in index:
            index[key] = len(verts)
            verts.append(point)
            radii.append(radius)
        else:
            radii[index[key]] = max(radii[index[key]], radius)
        return index[key]

    for name, (r_head, r_tail) in BODY.items():
        bone = rig.data.bones.get(name)
        if bone is None:
            continue
        head = vertex(tuple(bone.head_local), r_head)
        if not name.startswith("DEF-spine") and name.count(".") == 1 and not any(head in e for e in edges):
            # The start of a limb chain (clavicle, thigh): joined to the nearest spine point, so the
            # Skin modifier grows one connected body.
            spine = [i for i, v in enumerate(verts) if i != head and radii[i] >= 0.09]
            nearest = min(spine, key=lambda i: (Vector(verts[i]) - Vector(verts[head])).length)
            edges.append((nearest, head))
        edges.append((head, vertex(tuple(bone.tail_local), r_tail)))
    mesh = bpy.data.meshes.new("body")
    mesh.from_pydata(verts, edges, [])
    body = bpy.data.objects.new("body", mesh)
    bpy.context.scene.collection.objects.link(body)
    skin = body.modifiers.new("skin", "SKIN")
    skin.branch_smoothing = 1.0
    body.modifiers.new("smooth", "SUBSURF").levels = 2
    for vertex_data, radius in zip(mesh.skin_vertices[0].data, radii):
        vertex_data.radius = (radius, radius)
    mesh.skin_vertices[0].data[0].use_root = True
    bpy.context.view_layer.objects.active = body
    body.select_set(True)
    for modifier in list(body.modifiers):
        bpy.ops.object.modifier_apply(modifier=modifier.name)
    del skin
    bpy.ops.object.shade_smooth()
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj in (body, rig))
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.parent_set(type="ARMATURE_AUTO")
    return body


def main():
    rig = generated_rig()
    mannequin(rig)
    import gesturegen_blender

    gesturegen_blender.register()
    scene = bpy.context.scene
    scene.render.fps, scene.frame_start = 30, 1
    folder = tempfile.mkdtemp(prefix="gesturegen-rigify-render-")
    clip = os.path.join(folder, "gesture.clip.json")
    subprocess.run([sys.executable if "python" in sys.executable else "/usr/bin/python3",
                    os.path.join(ROOT, "tests", "tools", "make_test_clip.py"), clip, "--frames", "60"], check=True)
    bpy.context.view_layer.objects.active = rig
    assert bpy.ops.gesturegen.generate(clip_path=clip) == {"FINISHED"}

    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "SINGLE"
    scene.render.resolution_x, scene.render.resolution_y = 420, 600
    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    camera.data.type = "ORTHO"
    camera.data.ortho_scale = 2.1
    scene.collection.objects.link(camera)
    scene.camera = camera
    target = Vector((0, 0, 1.05))
    direction = Vector((0.45, -1.0, 0.12)).normalized()
    camera.location = target + 6 * direction
    camera.rotation_euler = (-direction).to_track_quat("-Z", "Y").to_euler()
    for obj in bpy.context.view_layer.objects:  # only the body in the picture, not the rig's widgets
        obj.hide_render = obj.type != "MESH" or obj.name != "body"
    frames = (1, 40, 80)
    stills = []
    for frame in frames:
        scene.frame_set(frame)
        scene.render.filepath = os.path.join(folder, f"frame_{frame:03d}.png")
        bpy.ops.render.render(write_still=True)
        stills.append(bpy.data.images.load(scene.render.filepath))
    # Side by side into one image.
    width, height = scene.render.resolution_x, scene.render.resolution_y
    combined = bpy.data.images.new("combined", width * len(stills), height)
    pixels = [0.0] * (width * len(stills) * height * 4)
    for i, still in enumerate(stills):
        data = list(still.pixels)
        for row in range(height):
            start = (row * width * len(stills) + i * width) * 4
            pixels[start:start + width * 4] = data[row * width * 4:(row + 1) * width * 4]
    combined.pixels = pixels
    combined.filepath_raw = out
    combined.file_format = "PNG"
    combined.save()
    print(f"render_rigify_example: {out} (scene frames {frames})")


main()
