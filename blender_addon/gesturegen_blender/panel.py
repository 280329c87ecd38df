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


def bonemap_choice(settings):
    """What the operators' `bonemap` argument is for the panel's choice: AUTO, a preset, or the
    chosen file ("FILE" while none is chosen, which the operators refuse by name)."""
    return (settings.bonemap_path or "FILE") if settings.bonemap == "FILE" else settings.bonemap


def _wrapped(text, width=32, lines=6):
    """A long message as short lines the sidebar shows whole."""
    import textwrap

    return textwrap.wrap(text, width)[:lines]


class GESTUREGEN_PT_gesture(bpy.types.Panel):
    bl_label = "Gesture"
    bl_idname = "GESTUREGEN_PT_gesture"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Gesture"

    def draw(self, context):
        # Laid out for the sidebar's default width (about 20 characters beside an icon): every
        # field's label sits on its own line above the field (a label beside a field is cut to
        # "Trans…" there), the bone map reads as one "joint → bone" row per joint, and Generate
        # comes before the list so it stays in view.
        layout = self.layout
        settings = context.scene.gesturegen
        try:
            native.module()
        except RuntimeError as error:
            layout.label(text="gesturegen module missing", icon="ERROR")
            layout.label(text=str(error)[:120])
            return

        column = layout.column(align=True)
        for name in ("audio_path", "sound_strip", "transcript_path", "text", "model_path", "memory_strength", "clip_path"):
            column.label(text=settings.bl_rna.properties[name].name)
            editor = context.scene.sequence_editor
            if name == "sound_strip" and editor is not None:  # picked from the sequencer's strips
                strips = "strips" if hasattr(editor, "strips") else "sequences"
                column.prop_search(settings, name, editor, strips, text="")
            else:
                column.prop(settings, name, text="")

        armature = context.active_object
        box = layout.box()
        if armature is None or armature.type != "ARMATURE":
            box.label(text="Select an armature", icon="ARMATURE_DATA")
            box.operator("gesturegen.add_default_character", icon="OUTLINER_OB_ARMATURE")
            return
        box.label(text=f"Target: {armature.name}", icon="ARMATURE_DATA")
        box.label(text="Bone map")
        box.prop(settings, "bonemap", text="")
        if settings.bonemap == "FILE":
            box.prop(settings, "bonemap_path", text="")

        bonemap = bonemap_choice(settings)
        generate = layout.row()
        generate.scale_y = 1.5
        op = generate.operator("gesturegen.generate", icon="PLAY_SOUND")
        op.audio_path = settings.audio_path
        op.sound_strip = settings.sound_strip
        op.transcript_path = settings.transcript_path
        op.text = settings.text
        op.model_path = settings.model_path
        op.clip_path = settings.clip_path
        op.memory_strength = settings.memory_strength
        op.use_dictionary = settings.use_dictionary
        op.bonemap = bonemap

        mapping, problem = matched_joints(armature, settings.bonemap, settings.bonemap_path)
        joints = layout.box().column(align=True)
        if problem:
            joints.label(text="Bone map problem:", icon="ERROR")
            for line in _wrapped(problem):
                joints.label(text=line)
        else:
            joints.label(text="Matched joints", icon="BONE_DATA")
            for joint in _JOINTS:
                joints.label(text=f"{joint} \u2192 {mapping.get(joint) or '(none)'}")

        row = layout.column(align=True)  # one button a line: side by side they are cut
        row.operator("gesturegen.add_default_character", icon="OUTLINER_OB_ARMATURE")
        row.operator("gesturegen.export_gltf", icon="EXPORT")
        row.operator("gesturegen.export_fbx", icon="EXPORT")


class GESTUREGEN_UL_dictionary(bpy.types.UIList):
    def draw_item(self, _context, layout, _data, entry, _icon, _active, _property):
        row = layout.row(align=True)
        row.prop(entry, "enabled", text="")
        row.label(text=entry.phrase)
        row.label(text=f"{entry.frame_count / 15:.1f} s")


class GESTUREGEN_PT_dictionary(bpy.types.Panel):
    """Your gestures for your words: the scene's gesture dictionary (docs/dictionary.md)."""

    bl_label = "Gesture dictionary"
    bl_idname = "GESTUREGEN_PT_dictionary"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Gesture"
    bl_parent_id = "GESTUREGEN_PT_gesture"

    def draw(self, context):
        # The main panel's rules at the sidebar's default width: a text or choice field's label on
        # its own line above it, one button a line (side by side they are cut to "Preview …").
        layout = self.layout
        settings = context.scene.gesturegen
        layout.prop(settings, "use_dictionary")
        layout.template_list("GESTUREGEN_UL_dictionary", "", settings, "dictionary", settings, "dictionary_index", rows=3)
        if 0 <= settings.dictionary_index < len(settings.dictionary):
            entry = settings.dictionary[settings.dictionary_index]
            column = layout.column(align=True)
            _labelled(column, entry, ("phrase", "hand"))
            for name in ("strength", "offset", "threshold"):
                column.prop(entry, name)
            preview = column.operator("gesturegen.dictionary_preview", icon="PLAY")
            preview.bonemap = bonemap_choice(settings)
            column.operator("gesturegen.dictionary_remove_gesture", icon="REMOVE")
        box = layout.box()
        box.label(text="New gesture", icon="ARMATURE_DATA")
        column = box.column(align=True)
        _labelled(column, settings, ("gesture_phrase",))
        for name in ("gesture_first", "gesture_last", "gesture_stroke"):
            column.prop(settings, name)
        _labelled(column, settings, ("gesture_hand",))
        op = box.operator("gesturegen.dictionary_add_gesture", icon="ADD")
        op.phrase = settings.gesture_phrase
        op.frame_first = settings.gesture_first
        op.frame_last = settings.gesture_last
        op.stroke_frame = settings.gesture_stroke
        op.hand = settings.gesture_hand
        op.bonemap = bonemap_choice(settings)
        column = layout.column(align=True)
        column.operator("gesturegen.dictionary_save", icon="EXPORT")
        column.operator("gesturegen.dictionary_load", icon="IMPORT")


def _labelled(column, owner, names):
    """Each field with its label on the line above it."""
    for name in names:
        column.label(text=owner.bl_rna.properties[name].name)
        column.prop(owner, name, text="")
