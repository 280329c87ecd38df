"""Run by `gesturegen export-fbx` in headless Blender: reads the retargeted glTF gesturegen wrote
(the rig with the clip appended as its last animation), and writes FBX through Blender's own FBX
exporter with the add-on's settings (blender_addon/gesturegen_blender/fbx_writer.py).

  blender -b --factory-startup --python-exit-code 1 --python scripts/blender_export_fbx.py -- \
      --glb IN.glb --out OUT.fbx --fps FPS --animation NAME

Time: the glTF's keyframe k is at k / FPS seconds; the scene runs at FPS (a fraction when FPS is
not whole: fps / fps_base), so Blender's glTF importer puts keyframe k on scene frame k, the FBX is
baked on every frame of the Action's range, and Blender's FBX exporter writes frame f at f / FPS
seconds: FBX key k is at k / FPS s, the clip's own times (as in the glTF and BVH outputs; Blender's
FBX importer, by default, shows it from frame 1)."""
import argparse
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "blender_addon",
                                "gesturegen_blender"))
import compat  # noqa: E402  (plain modules: they need neither the add-on nor gesturegen)
import fbx_writer  # noqa: E402


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="blender_export_fbx.py")
    parser.add_argument("--glb", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--fps", type=float, required=True)
    parser.add_argument("--animation", required=True)
    args = parser.parse_args(argv)

    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    scene = bpy.context.scene
    whole = round(args.fps)
    if abs(args.fps - whole) < 1e-6:
        scene.render.fps, scene.render.fps_base = int(whole), 1.0
    else:
        scene.render.fps = int(math.ceil(args.fps))
        scene.render.fps_base = scene.render.fps / args.fps
    # SMOOTH: Blender 3.4's importer fails in its default shading path with Debian's numpy.
    if compat.import_gltf(args.glb, import_shading="SMOOTH") != {"FINISHED"}:
        raise RuntimeError(f"Blender could not import {args.glb}")
    armature = next((obj for obj in scene.objects if obj.type == "ARMATURE"), None)
    if armature is None:
        raise RuntimeError(f"{args.glb} holds no armature")
    action = next((a for a in bpy.data.actions if a.name.startswith(args.animation)), None)
    if action is None:
        raise RuntimeError(f"{args.glb} holds no animation '{args.animation}'")
    compat.assign_action(armature.animation_data_create(), action)
    for track in list(armature.animation_data.nla_tracks):  # only the gesture, not the importer's NLA
        armature.animation_data.nla_tracks.remove(track)
    start, end = (int(round(f)) for f in action.frame_range)
    meshes = [obj for obj in scene.objects if obj.type == "MESH" and any(
        m.type == "ARMATURE" and m.object == armature for m in obj.modifiers)]
    fbx_writer.write_fbx(bpy.context, armature, meshes, args.out, start, end)
    print(f"blender_export_fbx: {args.out}: '{armature.name}', {len(meshes)} meshes, frames {start}-{end}")


main()
