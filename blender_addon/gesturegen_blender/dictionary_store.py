"""The gesture dictionary kept in the .blend (docs/dictionary.md, "In Blender"): per scene, a
list of entries Blender saves, undoes and redoes like any other property. An entry holds what a
.dict.json entry holds: the phrase, its settings, and the motion as ted10 direction vectors at
15 fps in the dataset frame, flattened (frames × 27 floats), with its source as JSON text.
to_dictionary() and from_dictionary() convert to and from the module's GestureDictionary, which
reads, writes and checks the file format; Generate hands that object to the model."""
import json

import bpy
import numpy as np

HANDS = [("both", "Both", "Both arms"),
         ("left", "Left", "The left arm"),
         ("right", "Right", "The right arm"),
         ("either", "Either", "The motion's own arm, or mirrored onto the other when that one is busy")]


class GestureGenDictionaryEntry(bpy.types.PropertyGroup):
    phrase: bpy.props.StringProperty(name="Phrase", description="The words that play this entry")
    hand: bpy.props.EnumProperty(name="Hand", items=HANDS, default="both")
    strength: bpy.props.FloatProperty(name="Strength", default=1.0, min=0.0, max=1.0,
                                      description="How closely the arms follow it (1: exactly)")
    offset: bpy.props.IntProperty(name="Offset", default=0,
                                  description="Frames at 15 fps the stroke lands after the word's onset")
    enabled: bpy.props.BoolProperty(name="Enabled", default=True)
    threshold: bpy.props.FloatProperty(name="Similarity", default=0.0, min=0.0, max=1.0,
                                       description="Cosine above which a similar phrase plays it; 0: the default")
    stroke: bpy.props.IntProperty(name="Stroke", min=0, description="The entry frame (15 fps) on the word's onset")
    frame_count: bpy.props.IntProperty(name="Frames", min=0)
    # JSON text, not a float array property: those hold at most 32 values.
    dir_vecs: bpy.props.StringProperty(name="Motion", description="frames × 27 direction vectors, JSON")
    source: bpy.props.StringProperty(name="Source", description="Where the motion came from, JSON")


def motion_of(entry):
    """The entry's (frames, 9, 3) float32 direction vectors."""
    return np.asarray(json.loads(entry.dir_vecs), dtype=np.float32).reshape(-1, 9, 3)


def to_dictionary(gesturegen, entries):
    """A GestureDictionary of the scene's entries (the module checks each one)."""
    dictionary = gesturegen.GestureDictionary()
    for entry in entries:
        dictionary.add(entry.phrase, motion_of(entry), stroke=entry.stroke, hand=entry.hand,
                       strength=entry.strength, offset=entry.offset,
                       threshold=entry.threshold if entry.threshold > 0 else None, enabled=entry.enabled,
                       source=json.loads(entry.source or "{}"))
    return dictionary


def append_entry(entries, values):
    """Adds one of GestureDictionary.entries' dicts to the scene's list; returns it."""
    entry = entries.add()
    entry.phrase = values["phrase"]
    entry.hand = values["hand"]
    entry.strength = values["strength"]
    entry.offset = values["offset"]
    entry.enabled = values["enabled"]
    entry.threshold = values["threshold"] or 0.0
    entry.stroke = values["stroke"]
    motion = np.asarray(values["dir_vecs"], dtype=np.float32).reshape(-1, 27)
    entry.frame_count = len(motion)
    entry.dir_vecs = json.dumps([round(float(v), 6) for v in motion.ravel()])
    entry.source = json.dumps(values["source"])
    return entry


def from_dictionary(entries, dictionary):
    """Replaces the scene's entries with the dictionary's."""
    entries.clear()
    for values in dictionary.entries:
        append_entry(entries, values)
