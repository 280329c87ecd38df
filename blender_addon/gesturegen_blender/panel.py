"""The sidebar panel "Gesture" in the 3D view: inputs, the target armature (the active object),
the bone map with the joints it matched, Generate, the default character and glTF export."""
import bpy

from . import native, rig_description

_JOINTS = ("spine", "neck", "nose", "head", "l_shoulder", "l_elbow", "l_wrist",
           "r_shoulder", "r_elbow", "r_wrist")
_match_cache = {}  # (armature name, bone names, choice) → (map or None, error text or None)


def matched_joints(armature, choice, path):
    """({joint: bone or None}, None) or (None, why not) for the panel; cached per armature."""
    names = tuple(bone.name for bone in armature.data.bones)
    key = (armature.name, names, choice, path)
    if key not in _match_cache:
        try:
            gesturegen = native.module()
            if choice == "AUTO":
                result = (gesturegen.detect_bonemap(list(names), f"armature '{armature.name}'"), None)
            elif choice == "FILE":
                result = (None, "checked when generating") if path else (None, "choose a bone-map file")
            else:
                mapping = gesturegen.default_bonemap_presets()[choice]
                missing = [bone for bone in mapping.values() if bone and bone not in names]
                result = (mapping, None) if not missing else (None, "not in the armature: " + ", ".join(missing))
        except native.input_error_types() as error:
            result = (None, str(error))
        if len(_match_cache) > 64:
            _match_cache.clear()
        _match_cache[key] = result
    return _match_cache[key]


class GESTUREGEN_PT_gesture(bpy.types.Panel):
    bl_label = "Gesture"
    bl_idname = "GESTUREGEN_PT_gesture"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Gesture"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.gesturegen
        try:
            native.module()
        except RuntimeError as error:
            layout.label(text="gesturegen module missing", icon="ERROR")
            layout.label(text=str(error)[:120])
            return

        column = layout.column(align=True)
        column.prop(settings, "audio_path")
        column.prop(settings, "transcript_path")
        column.prop(settings, "text")
        layout.prop(settings, "model_path")
        layout.prop(settings, "clip_path")

        armature = context.active_object
        box = layout.box()
        if armature is None or armature.type != "ARMATURE":
            box.label(text="Select an armature", icon="ARMATURE_DATA")
            box.operator("gesturegen.add_default_character", icon="OUTLINER_OB_ARMATURE")
            return
        box.label(text=f"Target: {armature.name}", icon="ARMATURE_DATA")
        box.prop(settings, "bonemap")
        if settings.bonemap == "FILE":
            box.prop(settings, "bonemap_path")
        mapping, problem = matched_joints(armature, settings.bonemap, settings.bonemap_path)
        if problem:
            box.label(text=problem[:160], icon="ERROR")
        else:
            grid = box.grid_flow(columns=2, even_columns=False, align=True)
            for joint in _JOINTS:
                grid.label(text=joint)
                grid.label(text=mapping.get(joint) or "—")

        bonemap = (settings.bonemap_path or "FILE") if settings.bonemap == "FILE" else settings.bonemap
        op = layout.operator("gesturegen.generate", icon="PLAY_SOUND")
        op.audio_path = settings.audio_path
        op.transcript_path = settings.transcript_path
        op.text = settings.text
        op.model_path = settings.model_path
        op.clip_path = settings.clip_path
        op.bonemap = bonemap
        row = layout.row(align=True)
        row.operator("gesturegen.add_default_character", icon="OUTLINER_OB_ARMATURE")
        row.operator("gesturegen.export_gltf", icon="EXPORT")
