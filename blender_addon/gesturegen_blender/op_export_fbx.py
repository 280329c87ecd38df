"""bpy.ops.gesturegen.export_fbx: the active armature with its gesture Action as FBX, through
Blender's own FBX exporter (fbx_writer.py: baked on every scene frame of the gesture, −Z forward,
Y up, no leaf bones; a control rig's deform bones only). The pose of every frame is what the add-on
keyed, so the FBX plays the same animation in Unity, Unreal, Maya or MotionBuilder."""
import os

import bpy

from . import control_rig, fbx_writer, rig_description
from .gesture_export import GestureExport


class GESTUREGEN_OT_export_fbx(GestureExport, bpy.types.Operator):
    """Export the active armature, its skinned meshes and its gesture animation as FBX"""

    bl_idname = "gesturegen.export_fbx"
    bl_label = "Export FBX"
    bl_options = {"REGISTER"}

    filepath: bpy.props.StringProperty(name="File", subtype="FILE_PATH")
    filter_glob: bpy.props.StringProperty(default="*.fbx", options={"HIDDEN"})
    extensions = (".fbx",)

    def _run(self, context):
        armature, out, _stored = self.gesture_to_export(context)
        if not os.path.isdir(os.path.dirname(os.path.abspath(out))):
            raise ValueError(f"the folder of '{self.filepath}' does not exist")
        action = armature.animation_data.action
        start, end = (int(round(f)) for f in action.frame_range)
        meshes = rig_description.deformed_meshes(armature, context.view_layer.objects)
        deform_only = control_rig.is_generated_rigify(armature)
        fbx_writer.write_fbx(context, armature, meshes, out, start, end, deform_only=deform_only)
        self.report({"INFO"}, f"wrote {out}: '{armature.name}' with {len(meshes)} meshes, frames {start}–{end}")
        return {"FINISHED"}
