"""Bad input to the add-on's operators cancels with an error report naming the problem (bpy.ops
raises RuntimeError carrying the report), Blender keeps running, and the armature keeps the
action it had."""
import json
import os
import pathlib
import sys
import tempfile
import unittest

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_addon_support as support  # noqa: E402

WORK = tempfile.TemporaryDirectory(prefix="gesturegen-addon-bad-")
support.install_addon(WORK.name)
from gesturegen_blender import compat, native  # noqa: E402

gesturegen = native.module()
GOOD_CLIP = pathlib.Path(WORK.name) / "good.clip.json"
gesturegen.write_clip(str(GOOD_CLIP), support.make_clip(10), fps=15.0)


class BadInput(unittest.TestCase):
    def setUp(self):
        self.arm = support.build_armature("target", support.mixamo_bones())
        self.assertEqual(bpy.ops.gesturegen.generate(clip_path=str(GOOD_CLIP)), {"FINISHED"})
        self.action = self.arm.animation_data.action

    def tearDown(self):
        for obj in list(bpy.data.objects):
            bpy.data.objects.remove(obj)
        bpy.context.view_layer.update()

    def assert_cancelled(self, operator, *needles, **kwargs):
        with self.assertRaises(RuntimeError) as raised:
            operator(**kwargs)
        message = str(raised.exception)
        for needle in needles:
            self.assertIn(needle, message)
        if self.arm.name in bpy.data.objects:
            self.assertEqual(self.arm.animation_data.action, self.action)  # nothing lost
        return message

    def test_missing_clip_file(self):
        self.assert_cancelled(bpy.ops.gesturegen.generate, "/nonexistent/talk.clip.json",
                              clip_path="/nonexistent/talk.clip.json")

    def test_corrupt_clip_names_file_and_field(self):
        bad = pathlib.Path(WORK.name) / "bad.clip.json"
        document = json.loads(GOOD_CLIP.read_text())
        document["fps"] = -3
        bad.write_text(json.dumps(document))
        self.assert_cancelled(bpy.ops.gesturegen.generate, str(bad), "fps", clip_path=str(bad))

    def test_missing_audio_file(self):
        self.assert_cancelled(bpy.ops.gesturegen.generate, "nowhere.wav",
                              clip_path=str(GOOD_CLIP), audio_path="/tmp/nowhere.wav")

    def test_nothing_to_generate_from(self):
        self.assert_cancelled(bpy.ops.gesturegen.generate, "nothing to generate from")

    def test_active_object_not_an_armature(self):
        mesh = bpy.data.objects.new("plain", bpy.data.meshes.new("plain"))
        bpy.context.scene.collection.objects.link(mesh)
        bpy.context.view_layer.objects.active = mesh
        self.assert_cancelled(bpy.ops.gesturegen.generate, "armature", clip_path=str(GOOD_CLIP))

    def test_armature_without_arms_cannot_be_mapped(self):
        torso = [b for b in support.mixamo_bones() if "Arm" not in b[0] and "Hand" not in b[0]]
        armless = support.build_armature("armless", torso)
        message = self.assert_cancelled(bpy.ops.gesturegen.generate, "armless", clip_path=str(GOOD_CLIP))
        self.assertIn("l_elbow", message)
        self.assertIsNone(armless.animation_data)

    def test_preset_that_does_not_fit_the_armature(self):
        self.assert_cancelled(bpy.ops.gesturegen.generate, "DEF-", "not a joint",
                              clip_path=str(GOOD_CLIP), bonemap="rigify")

    def test_file_bonemap_without_a_file(self):
        self.assert_cancelled(bpy.ops.gesturegen.generate, "no bone-map file", clip_path=str(GOOD_CLIP),
                              bonemap="FILE")

    def test_users_own_action_is_kept_when_replaced(self):
        own = bpy.data.actions.new("hand made")
        self.arm.animation_data.action = own
        self.assertEqual(bpy.ops.gesturegen.generate(clip_path=str(GOOD_CLIP)), {"FINISHED"})
        self.assertIn("hand made", bpy.data.actions)
        self.assertTrue(own.use_fake_user)  # survives saving the .blend
        self.action = self.arm.animation_data.action

    def test_missing_bonemap_file(self):
        self.assert_cancelled(bpy.ops.gesturegen.generate, "/tmp/none.bonemap.json",
                              clip_path=str(GOOD_CLIP), bonemap="/tmp/none.bonemap.json")

    def test_a_sound_strip_that_is_not_there_or_not_a_sound(self):
        scene = bpy.context.scene
        editor = scene.sequence_editor or scene.sequence_editor_create()
        self.assert_cancelled(bpy.ops.gesturegen.generate, "Sound strip 'nowhere'", "not a strip",
                              sound_strip="nowhere")
        wav = pathlib.Path(WORK.name) / "strip.wav"
        gesturegen.write_wav(str(wav), gesturegen.speak("hello there")["samples"])
        compat.sequencer_strips(editor).new_sound("speech", str(wav), 1, 1)
        self.assert_cancelled(bpy.ops.gesturegen.generate, "not both", sound_strip="speech", audio_path=str(wav))
        shot = compat.sequencer_strips(editor).new_scene("shot", bpy.data.scenes.new("other"), 2, 1)
        self.assert_cancelled(bpy.ops.gesturegen.generate, "not a sound strip", sound_strip=shot.name)

    def test_model_path_that_does_not_exist(self):
        self.assert_cancelled(bpy.ops.gesturegen.generate, text="hello there", model_path="/tmp/no-model")

    def test_export_without_a_gesture_action(self):
        plain = support.build_armature("plain_rig", support.mixamo_bones())
        bpy.context.view_layer.objects.active = plain
        self.assert_cancelled(bpy.ops.gesturegen.export_gltf, "no gesture action",
                              filepath=str(pathlib.Path(WORK.name) / "x.glb"))

    def test_export_to_a_wrong_extension(self):
        self.assert_cancelled(bpy.ops.gesturegen.export_gltf, ".glb or .gltf",
                              filepath=str(pathlib.Path(WORK.name) / "x.fbx"))


class ModuleErrors(unittest.TestCase):
    def test_rig_description_errors_are_input_errors(self):
        rig = {"name": "broken", "names": ["a", "b"], "parents": [None, "zzz"], "matrices": [[[1, 0, 0, 0]] * 4] * 2}
        with self.assertRaises(gesturegen.InputError) as raised:
            gesturegen.retarget(str(GOOD_CLIP), rig)
        self.assertIn("zzz", str(raised.exception))
        self.assertTrue(issubclass(gesturegen.InputError, ValueError))

    def test_detect_lists_missing_joints(self):
        with self.assertRaises(gesturegen.InputError) as raised:
            gesturegen.detect_bonemap(["Hips", "Spine", "Neck", "Head"], "tiny rig")
        self.assertIn("tiny rig", str(raised.exception))


if __name__ == "__main__":
    support.run(BadInput, ModuleErrors)
