"""The gesture dictionary in Blender (docs/dictionary.md, "In Blender"): Add Gesture turns a
hand-keyed range of an armature's Action into an entry whose motion is Blender's own FK of those
keys; the entries live in the .blend (saved and loaded with it) and in .dict.json files; Add is
one undo step; Generate plays the entry where its phrase is spoken, so the keyed arms over the
phrase are the entry's (the optional part: needs the generator and a model)."""
import math
import os
import pathlib
import sys
import tempfile
import unittest

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_addon_support as support  # noqa: E402

WORK = tempfile.TemporaryDirectory(prefix="gesturegen-addon-dictionary-")
INSTALLED = pathlib.Path(support.install_addon(WORK.name))
from gesturegen_blender import assets, dictionary_store, native, stored_clip  # noqa: E402

gesturegen = native.module()
MODEL = os.environ.get("GESTUREGEN_MODEL") or assets.demo_model()
BONEMAP = gesturegen.default_bonemap_presets()["mixamo"]


def keyed_speaker(name="speaker"):
    """A Mixamo armature whose right arm rises and left forearm swings over scene frames 1–31
    (30 fps), keyed by hand as an animator would."""
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 30, 1.0
    arm = support.build_armature(name, support.mixamo_bones())
    bpy.ops.object.mode_set(mode="POSE")
    pose = arm.pose.bones
    for frame, t in ((1, 0.0), (16, 1.0), (31, 0.3)):
        right, left = pose["mixamorig:RightArm"], pose["mixamorig:LeftForeArm"]
        for bone in (right, left):
            bone.rotation_mode = "XYZ"
        right.rotation_euler = (0.0, 0.0, math.radians(-70 * t))
        left.rotation_euler = (math.radians(50 * t), 0.0, 0.0)
        right.keyframe_insert("rotation_euler", frame=frame)
        left.keyframe_insert("rotation_euler", frame=frame)
    bpy.ops.object.mode_set(mode="OBJECT")
    return arm


def add_gesture(phrase="enormous", undo=False):
    settings = bpy.context.scene.gesturegen
    arguments = dict(phrase=phrase, frame_first=1, frame_last=31, stroke_frame=16, hand="both", bonemap="mixamo")
    if undo:
        return bpy.ops.gesturegen.dictionary_add_gesture("EXEC_DEFAULT", True, **arguments)
    result = bpy.ops.gesturegen.dictionary_add_gesture(**arguments)
    return result if result != {"FINISHED"} else settings.dictionary[-1]


class AddGesture(unittest.TestCase):
    def test_the_entry_is_blenders_own_fk_of_the_keys_at_15_fps(self):
        arm = keyed_speaker()
        bpy.context.scene.frame_set(5)
        entry = add_gesture()
        self.assertEqual(bpy.context.scene.frame_current, 5)  # the scene's frame is put back
        self.assertEqual(entry.frame_count, 16)  # scene frames 1, 3, …, 31
        self.assertEqual(entry.stroke, 8)       # scene frame 16 is 15/30 s in: entry frame 7.5, rounded
        motion = dictionary_store.motion_of(entry)
        expected = support.expected_vectors(motion, arm, BONEMAP)  # the entry in armature space
        for k in range(0, 16, 3):
            for b, v in support.posed_vectors(arm, BONEMAP, 1 + 2 * k).items():
                self.assertLess(support.angle_deg(v, expected[k, b]), 0.5, (k, b))

    def test_preview_keys_the_entry_and_keeps_the_armatures_own_action(self):
        arm = keyed_speaker()
        own = arm.animation_data.action
        entry = add_gesture()
        motion = dictionary_store.motion_of(entry)
        self.assertEqual(bpy.ops.gesturegen.dictionary_preview(bonemap="mixamo"), {"FINISHED"})
        self.assertIsNot(arm.animation_data.action, own)
        self.assertIn(own.name, bpy.data.actions)  # kept, with a fake user
        self.assertTrue(own.use_fake_user)
        _, bonemap, start = stored_clip.load(arm.animation_data.action)
        expected = support.expected_vectors(motion, arm, bonemap)
        for k in range(0, len(motion), 4):
            for b, v in support.posed_vectors(arm, bonemap, start + 2 * k).items():
                self.assertLess(support.angle_deg(v, expected[k, b]), 1.5, (k, b))

    def test_a_stroke_outside_the_range_is_refused_and_nothing_is_added(self):
        keyed_speaker()
        before = len(bpy.context.scene.gesturegen.dictionary)
        with self.assertRaises(RuntimeError):  # the operator's ERROR report, as a script sees it
            bpy.ops.gesturegen.dictionary_add_gesture(phrase="big", frame_first=1, frame_last=31, stroke_frame=40,
                                                       bonemap="mixamo")
        self.assertEqual(len(bpy.context.scene.gesturegen.dictionary), before)

    def test_the_dictionary_is_saved_with_the_blend_and_to_a_file_and_undo_removes_an_entry(self):
        keyed_speaker()
        entries = bpy.context.scene.gesturegen.dictionary
        entries.clear()
        add_gesture("enormous")
        add_gesture("over there")
        blend = pathlib.Path(WORK.name) / "dictionary.blend"
        bpy.ops.wm.save_as_mainfile(filepath=str(blend))
        bpy.ops.wm.open_mainfile(filepath=str(blend))
        entries = bpy.context.scene.gesturegen.dictionary
        self.assertEqual([e.phrase for e in entries], ["enormous", "over there"])
        path = pathlib.Path(WORK.name) / "mine.dict.json"
        self.assertEqual(bpy.ops.gesturegen.dictionary_save(filepath=str(path)), {"FINISHED"})
        self.assertEqual([e["phrase"] for e in gesturegen.read_dictionary(str(path)).entries], ["enormous", "over there"])
        self.assertEqual(bpy.ops.gesturegen.dictionary_remove_gesture(index=0), {"FINISHED"})
        self.assertEqual([e.phrase for e in entries], ["over there"])
        self.assertEqual(bpy.ops.gesturegen.dictionary_load(filepath=str(path)), {"FINISHED"})
        entries = bpy.context.scene.gesturegen.dictionary
        self.assertEqual([e.phrase for e in entries], ["enormous", "over there"])

        window = bpy.context.window_manager.windows[0]
        with bpy.context.temp_override(window=window):
            bpy.ops.ed.undo_push(message="start")
            bpy.context.view_layer.objects.active = bpy.data.objects["speaker"]
            self.assertEqual(add_gesture("tiny", undo=True), {"FINISHED"})
            self.assertEqual(len(bpy.context.scene.gesturegen.dictionary), 3)
            self.assertEqual(bpy.ops.ed.undo(), {"FINISHED"})
        self.assertEqual([e.phrase for e in bpy.context.scene.gesturegen.dictionary], ["enormous", "over there"])


@unittest.skipUnless(hasattr(gesturegen, "load_model") and MODEL,
                     "no generator in this build or no model (set GESTUREGEN_MODEL)")
class GenerateWithTheDictionary(unittest.TestCase):
    TEXT = "Look at this enormous tower, it is really quite tall and very old."

    def test_the_keyed_arms_follow_the_entry_over_its_phrase(self):
        arm = keyed_speaker()
        entries = bpy.context.scene.gesturegen.dictionary
        entries.clear()
        entry = add_gesture("enormous")
        motion = dictionary_store.motion_of(entry)
        bpy.context.view_layer.objects.active = arm
        self.assertEqual(bpy.ops.gesturegen.generate(model_path=MODEL, text=self.TEXT, bonemap="mixamo"), {"FINISHED"})
        # What played where: the same generation through the module (generation is deterministic).
        clip = gesturegen.load_model(MODEL).generate(text=self.TEXT,
                                                     dictionary=dictionary_store.to_dictionary(gesturegen, entries))
        played = clip["provenance"]["gesture_dictionary"]["played"]
        self.assertEqual([p["phrase"] for p in played], ["enormous"])
        keyed, bonemap, start = stored_clip.load(arm.animation_data.action)
        np.testing.assert_allclose(keyed["dir_vecs"], clip["dir_vecs"], atol=1e-5)
        first = played[0]["stroke_frame"] - entry.stroke
        expected = support.expected_vectors(motion, arm, bonemap)
        for k in range(played[0]["stroke_frame"], played[0]["frames"][1]):
            for b, v in support.posed_vectors(arm, bonemap, start + 2 * k).items():
                if b in (4, 5, 7, 8):  # the four arm bones
                    self.assertLess(support.angle_deg(v, expected[k - first, b]), 1.5, (k, b))
        bpy.context.scene.gesturegen.use_dictionary = False


if __name__ == "__main__":
    support.run(AddGesture, GenerateWithTheDictionary)
