"""bpy.ops.gesturegen.export_gltf: the active armature's gesture Action as a glTF clip, written by
gesturegen's own exporter (retarget/gltf_export.h) rather than Blender's: Blender exports the
armature and its skinned meshes once, unanimated (glTF frame: +Y up), and gesturegen retargets the
clip kept on the Action onto that skin and appends it as a LINEAR rotation animation, keyframes at
the scene's fps (k / fps seconds)."""
import json
import os
import tempfile

import bpy

from . import native, rig_description
from .gesture_export import GestureExport


class GESTUREGEN_OT_export_gltf(GestureExport, bpy.types.Operator):
    """Export the active armature with its gesture animation as glTF (.glb or .gltf)"""

    bl_idname = "gesturegen.export_gltf"
    bl_label = "Export Gesture glTF"
    bl_options = {"REGISTER"}

    filepath: bpy.props.StringProperty(name="File", subtype="FILE_PATH")
    filter_glob: bpy.props.StringProperty(default="*.glb;*.gltf", options={"HIDDEN"})
    extensions = (".glb", ".gltf")

    def _run(self, context):
        armature, out, (clip, bonemap, _start) = self.gesture_to_export(context)
        gesturegen = native.module()
        scene = context.scene
        fps = scene.render.fps / scene.render.fps_base
        with tempfile.TemporaryDirectory(prefix="gesturegen-export-") as folder:
            clip_path = os.path.join(folder, "gesture.clip.json")
            rig_path = os.path.join(folder, "rig.glb")
            map_path = os.path.join(folder, "bonemap.json")
            gesturegen.write_clip(clip_path, clip["dir_vecs"], fps=clip["fps"], frame=clip["frame"])
            with open(map_path, "w", encoding="utf-8") as file:
                json.dump({"format": "gesturegen-bonemap", "version": 1,
                           "joints": {k: v for k, v in bonemap.items() if v is not None}}, file)
            self._export_rig(context, armature, rig_path)
            name = armature.animation_data.action.name
            summary = gesturegen.export_gltf(clip_path, rig_path, out, bonemap=map_path, fps=fps, name=name,
                                            body_collision=clip["body_collision"])  # as it was keyed
        self.report({"INFO"}, f"wrote {out}: animation '{summary['animation']}', "
                              f"{summary['animated_joints']} joints × {summary['keyframes']} keyframes")
        return {"FINISHED"}

    @staticmethod
    def _export_rig(context, armature, path):
        """The armature and the meshes it deforms, in their rest pose, without animation."""
        selection = [armature] + rig_description.deformed_meshes(armature, context.view_layer.objects)
        previous = (list(context.selected_objects), context.view_layer.objects.active,
                    armature.data.pose_position)
        for obj in context.view_layer.objects:
            obj.select_set(obj in selection)
        armature.data.pose_position = "REST"  # the nodes must carry the rest pose, not frame N's
        try:
            result = bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", use_selection=True,
                                               export_animations=False, export_skins=True,
                                               export_reset_pose_bones=True)
        finally:
            armature.data.pose_position = previous[2]
            for obj in context.view_layer.objects:
                obj.select_set(obj in previous[0])
            context.view_layer.objects.active = previous[1]
        if "FINISHED" not in result:
            raise RuntimeError("Blender's glTF exporter failed on the armature")
