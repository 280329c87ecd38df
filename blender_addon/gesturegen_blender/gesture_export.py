"""What the export operators (op_export_gltf.py, op_export_fbx.py) share: a file browser opened on
`//gesture<ext>`, bad input reported instead of raised, and the checks every export starts with
(an armature is active, the file name has the right extension, the armature has a gesture Action
made by Generate). An operator mixes this in beside bpy.types.Operator and sets `extensions`
(lower-case, the first is the default) and `_run(context)`."""
import bpy

from . import native, stored_clip


class GestureExport:
    extensions = (".glb",)

    def invoke(self, context, _event):
        if not self.filepath:
            self.filepath = bpy.path.ensure_ext(bpy.path.abspath("//gesture"), self.extensions[0])
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}

    def execute(self, context):
        try:
            return self._run(context)
        except native.input_error_types() as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}

    def gesture_to_export(self, context):
        """(armature, absolute output path, stored clip (clip, bonemap, start frame)) or raises
        ValueError saying what is missing."""
        armature = context.active_object
        if armature is None or armature.type != "ARMATURE":
            raise ValueError("the active object must be an armature with a gesture action")
        out = bpy.path.abspath(self.filepath)
        if not out.lower().endswith(self.extensions):
            raise ValueError(f"'{self.filepath}' must end in {' or '.join(self.extensions)}")
        stored = stored_clip.load(armature.animation_data.action if armature.animation_data else None)
        if stored is None:
            raise ValueError(f"'{armature.name}' has no gesture action: run Generate first")
        return armature, out, stored
