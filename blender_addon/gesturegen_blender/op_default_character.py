"""bpy.ops.gesturegen.add_default_character: imports the bundled character (assets/rigs/default.glb:
a skinned mesh on an armature whose bone names match the 'default' bone-map preset), puts the
bones' tails inside the body (bone_tails.py: the importer only guesses them) and makes its
armature the active object, ready for Generate."""
import bpy

from . import assets, bone_tails, compat


class GESTUREGEN_OT_add_default_character(bpy.types.Operator):
    """Add the bundled default character (rig and mesh)"""

    bl_idname = "gesturegen.add_default_character"
    bl_label = "Add Default Character"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        path = assets.default_rig()
        if not path:
            self.report({"ERROR"}, "the default character assets/rigs/default.glb is not bundled with this add-on")
            return {"CANCELLED"}
        before = set(bpy.data.objects)
        # import_shading='SMOOTH' is required: Blender 3.4's importer fails in its default
        # 'NORMALS' shading path with Debian's numpy 1.24.
        result = compat.import_gltf(path, import_shading="SMOOTH")
        if "FINISHED" not in result:
            self.report({"ERROR"}, f"importing {path} failed")
            return {"CANCELLED"}
        added = [obj for obj in bpy.data.objects if obj not in before]
        armatures = [obj for obj in added if obj.type == "ARMATURE"]
        if not armatures:
            self.report({"ERROR"}, f"{path} holds no armature")
            return {"CANCELLED"}
        armature = armatures[0]
        bone_tails.fit_tails(context, armature, [obj for obj in added if obj.type == "MESH"])
        for obj in context.view_layer.objects:
            obj.select_set(obj in added)
        context.view_layer.objects.active = armature
        self.report({"INFO"}, f"added the default character '{armature.name}' "
                              f"({len(armature.data.bones)} bones, {len(added) - 1} other objects)")
        return {"FINISHED"}
