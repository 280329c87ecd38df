"""What the panel edits, per scene: the inputs of one Generate."""
import bpy

from . import dictionary_store, native


_BONEMAP_ITEMS = []  # Blender keeps only pointers to dynamic enum strings: hold them here


def bonemap_items(_self, _context):
    if not _BONEMAP_ITEMS:
        items = [("AUTO", "Auto-detect", "Find the joints by bone names (Mixamo, Rigify DEF-, Unreal, ...)")]
        try:
            for name in native.module().default_bonemap_presets():
                items.append((name, name, f"The built-in '{name}' bone map"))
        except RuntimeError:
            pass
        items.append(("FILE", "Bone-map file", "A gesturegen-bonemap JSON file"))
        _BONEMAP_ITEMS.extend(items)
    return _BONEMAP_ITEMS


class GestureGenSceneSettings(bpy.types.PropertyGroup):
    audio_path: bpy.props.StringProperty(name="Audio", subtype="FILE_PATH",
                                         description="Speech WAV (any rate; resampled to 16 kHz)")
    transcript_path: bpy.props.StringProperty(name="Transcript", subtype="FILE_PATH",
                                              description="Optional. Word timings (JSON, Praat TextGrid), or plain "
                                              "text to align to the audio; empty: the words are recognised")
    sound_strip: bpy.props.StringProperty(name="Sound strip",
                                          description="Optional. A sound strip of the scene's sequencer to gesture to, "
                                          "instead of an Audio file: its sound is the speech and the gestures start "
                                          "where the strip's sound starts")
    text: bpy.props.StringProperty(name="Text", description="Typed text; spoken by the built-in voice "
                                   "when no audio is given, else the script aligned to the audio")
    model_path: bpy.props.StringProperty(name="Model", subtype="FILE_PATH",
                                         description="Empty: the add-on preference, else the bundled demo model")
    clip_path: bpy.props.StringProperty(name="Clip", subtype="FILE_PATH",
                                        description="Apply an existing .clip.json instead of generating")
    memory_strength: bpy.props.FloatProperty(
        name="Memory strength", default=1.0, min=0.0, max=1.0,
        description="A gesture-memory model: how strongly it follows the gestures it retrieves for the "
                    "words, 0 (from the audio alone) to 1 (as trained). Other models need 1")
    bonemap: bpy.props.EnumProperty(name="Bone map", items=bonemap_items)
    bonemap_path: bpy.props.StringProperty(name="Bone-map file", subtype="FILE_PATH")
    # The gesture dictionary (dictionary_store.py) and the fields of its Add Gesture.
    dictionary: bpy.props.CollectionProperty(type=dictionary_store.GestureGenDictionaryEntry)
    dictionary_index: bpy.props.IntProperty(name="Gesture", default=0)
    use_dictionary: bpy.props.BoolProperty(name="Use gesture dictionary", default=True,
                                           description="Generate plays the dictionary where its phrases are spoken")
    gesture_phrase: bpy.props.StringProperty(name="Phrase", description="The words that are to play the gesture")
    gesture_first: bpy.props.IntProperty(name="First frame", default=1)
    gesture_last: bpy.props.IntProperty(name="Last frame", default=30)
    gesture_stroke: bpy.props.IntProperty(name="Stroke frame", default=15,
                                          description="The frame of the range that lands on the word's onset")
    gesture_hand: bpy.props.EnumProperty(name="Hand", items=dictionary_store.HANDS, default="both")
