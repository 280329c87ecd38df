"""The Blender APIs that differ between the versions the add-on supports (3.4 to 5.0), each chosen
by what the running Blender has, never by its version number:
  - Actions: 4.4+ has slotted Actions (slots, layers, keyframe strips, channel bags; 5.0 removed
    the legacy Action.fcurves); 3.4 has only Action.fcurves.
  - the sequencer's strips: `SequenceEditor.strips` (4.4+; 5.0 removed `sequences`) or `sequences`.
  - render engines: EEVEE is "BLENDER_EEVEE_NEXT" on 4.2-4.5 and "BLENDER_EEVEE" before and after.
  - video output: 5.0 picks it as image_settings.media_type "VIDEO" before file_format "FFMPEG".
  - the glTF importer's options: only those the installed importer has are passed (4.x's
    disable_bone_shape, say, which 3.4 lacks).
Imported as `gesturegen_blender.compat` by the add-on and as `compat` by scripts/render_study.py."""
import bpy


def has_slotted_actions():
    return hasattr(bpy.types, "ActionSlot")


class ActionKeys:
    """Where an Action's F-curves are made: the armature's slot's channel bag (slotted Actions)
    or the Action itself (legacy)."""

    def __init__(self, action, channelbag=None):
        self.action = action
        self._channelbag = channelbag
        self._groups = {}

    def new_fcurve(self, data_path, index, group):
        if self._channelbag is None:
            return self.action.fcurves.new(data_path, index=index, action_group=group)
        curve = self._channelbag.fcurves.new(data_path, index=index)
        if group not in self._groups:  # 4.4/4.5's fcurves.new has no group argument: group by hand
            self._groups[group] = self._channelbag.groups.get(group) or self._channelbag.groups.new(group)
        curve.group = self._groups[group]
        return curve


def assign_new_action(animation_data, owner, name):
    """A new, empty Action assigned to `owner` (an object) through `animation_data`; with slotted
    Actions it has one slot for the owner, one layer with one keyframe strip and that slot's
    channel bag, and the slot is assigned too. Returns ActionKeys for filling it."""
    action = bpy.data.actions.new(name)
    if not has_slotted_actions():
        animation_data.action = action
        return ActionKeys(action)
    slot = action.slots.new(id_type="OBJECT", name=owner.name)
    strip = action.layers.new("Layer").strips.new(type="KEYFRAME")
    channelbag = strip.channelbags.new(slot)
    animation_data.action = action
    # Assigning the Action already picks the slot named after the owner; assigning that same
    # slot again crashes 4.5 and 5.0 on an armature object whose pose is not built yet.
    if animation_data.action_slot != slot:
        animation_data.action_slot = slot
    return ActionKeys(action, channelbag)


def assign_action(animation_data, action):
    """Plays `action` through `animation_data`; with slotted Actions also its slot: Blender picks
    one by name when it can, else the first slot suitable for the owner is taken (an imported
    Action has one)."""
    animation_data.action = action
    if has_slotted_actions() and action is not None and animation_data.action_slot is None:
        suitable = list(animation_data.action_suitable_slots)
        if suitable:
            animation_data.action_slot = suitable[0]


def action_fcurves(action, animation_data=None):
    """Every F-curve of the Action (with slotted Actions: of the slot `animation_data` plays, or of
    every slot when no animation data is given)."""
    if action is None:
        return []
    if not has_slotted_actions():
        return list(action.fcurves)
    slot = animation_data.action_slot if animation_data is not None else None
    curves = []
    for layer in action.layers:
        for strip in layer.strips:
            for channelbag in getattr(strip, "channelbags", ()):
                if slot is None or channelbag.slot == slot:
                    curves.extend(channelbag.fcurves)
    return curves


def sequencer_strips(editor):
    """The sequence editor's top-level strip collection (`strips` on 4.4+, `sequences` before)."""
    return editor.strips if hasattr(editor, "strips") else editor.sequences


def eevee_engine():
    """The identifier of EEVEE in this Blender, or None."""
    engines = {item.identifier for item in bpy.types.RenderSettings.bl_rna.properties["engine"].enum_items}
    for identifier in ("BLENDER_EEVEE_NEXT", "BLENDER_EEVEE"):
        if identifier in engines:
            return identifier
    return None


def render_engine(requested):
    """The engine identifier to set for a requested one: "EEVEE" (or either of its identifiers)
    becomes this Blender's EEVEE; others are returned as they are."""
    if requested in ("EEVEE", "BLENDER_EEVEE", "BLENDER_EEVEE_NEXT"):
        return eevee_engine() or requested
    return requested


def set_video_output(image_settings):
    """Render output to a movie through FFmpeg (the format, codecs and rates are set on
    scene.render.ffmpeg as before)."""
    if "media_type" in image_settings.bl_rna.properties:
        image_settings.media_type = "VIDEO"
    image_settings.file_format = "FFMPEG"


def import_gltf(filepath, **options):
    """bpy.ops.import_scene.gltf with the options this importer has (others are dropped: an
    option an older importer lacks keeps its behaviour). Bone shapes are off unless asked for:
    4.x's importer otherwise adds a shape mesh object per import, which would count as one more
    mesh of the character. Returns the operator's result."""
    options.setdefault("disable_bone_shape", True)
    known = {p.identifier for p in bpy.ops.import_scene.gltf.get_rna_type().properties}
    return bpy.ops.import_scene.gltf(filepath=filepath, **{k: v for k, v in options.items() if k in known})
