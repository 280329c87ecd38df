"""The add-on's compatibility module (blender_addon/gesturegen_blender/compat.py) in this
Blender: each choice it makes by capability is one this Blender accepts. Run through
tests/blender/blender_harness.py (ctest blender34/45/50.test_compat)."""
import os
import pathlib
import sys
import unittest

import bpy

SOURCE = pathlib.Path(os.environ.get("GESTUREGEN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(SOURCE / "blender_addon" / "gesturegen_blender"))
import compat  # noqa: E402


class Compat(unittest.TestCase):
    def test_eevee_identifier_is_an_engine_here(self):
        scene = bpy.context.scene
        engine = compat.render_engine("EEVEE")
        scene.render.engine = engine  # raises TypeError for an identifier this Blender lacks
        self.assertEqual(scene.render.engine, engine)
        self.assertEqual(compat.render_engine("BLENDER_WORKBENCH"), "BLENDER_WORKBENCH")
        print(f"Blender {bpy.app.version_string}: EEVEE is {engine}")

    def test_sound_strips_go_where_the_sequencer_lists_them(self):
        scene = bpy.context.scene
        editor = scene.sequence_editor_create()
        strips = compat.sequencer_strips(editor)
        self.assertTrue(hasattr(strips, "new_sound"))
        self.assertFalse(hasattr(editor, "strips") and strips != editor.strips)

    def test_video_output(self):
        settings = bpy.context.scene.render.image_settings
        compat.set_video_output(settings)
        self.assertEqual(settings.file_format, "FFMPEG")

    def test_keys_through_the_actions_api_this_blender_has(self):
        data = bpy.data.armatures.new("compat")
        owner = bpy.data.objects.new("compat", data)
        bpy.context.scene.collection.objects.link(owner)
        keys = compat.assign_new_action(owner.animation_data_create(), owner, "compat action")
        for channel in range(4):
            keys.new_fcurve('pose.bones["b"].rotation_quaternion', channel, "b")
        curves = compat.action_fcurves(owner.animation_data.action, owner.animation_data)
        self.assertEqual([c.array_index for c in curves], [0, 1, 2, 3])
        self.assertTrue(all(c.group is not None and c.group.name == "b" for c in curves))
        self.assertEqual(len(compat.action_fcurves(keys.action)), 4)
        if compat.has_slotted_actions():
            self.assertEqual(owner.animation_data.action_slot, keys.action.slots[0])
            self.assertFalse(hasattr(keys.action, "fcurves") and len(keys.action.layers) != 1)
            # Another object can play the same Action through assign_action: its slot is taken.
            other = bpy.data.objects.new("compat other", bpy.data.armatures.new("compat other"))
            compat.assign_action(other.animation_data_create(), keys.action)
            self.assertIsNotNone(other.animation_data.action_slot)
        else:
            print(f"Blender {bpy.app.version_string} has no slotted actions: keys in Action.fcurves")
            self.assertEqual(len(keys.action.fcurves), 4)

    def test_gltf_import_options_this_importer_lacks_are_dropped(self):
        with self.assertRaises(RuntimeError) as raised:  # a missing file: the importer ran
            compat.import_gltf("/nonexistent.glb", import_shading="SMOOTH", no_such_option=True)
        self.assertNotIn("no_such_option", str(raised.exception))


if __name__ == "__main__":
    suite = unittest.defaultTestLoader.loadTestsFromTestCase(Compat)
    if not unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite).wasSuccessful():
        raise SystemExit(1)
