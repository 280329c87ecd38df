"""Installs dist-style gesturegen_blender.zip into headless Blender the way a user does, then
applies clips with bpy.ops.gesturegen.generate(clip_path=...) to a Mixamo-named and a
Rigify-like armature built here (bone map auto-detected) and to the default character when it
has been made, and checks what Blender's own FK makes of the keys against the clip
(conversion of frames: see test_addon_support's docstring)."""
import json
import os
import pathlib
import struct
import sys
import tempfile
import time
import unittest

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_addon_support as support  # noqa: E402

TOLERANCE_DEG = 1.5
WORK = tempfile.TemporaryDirectory(prefix="gesturegen-addon-test-")
INSTALLED = support.install_addon(WORK.name)
from gesturegen_blender import compat, native  # noqa: E402

gesturegen = native.module()


def reset_scene(fps):
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    for action in list(bpy.data.actions):
        bpy.data.actions.remove(action)
    scene = bpy.context.scene
    if scene.sequence_editor:
        strips = compat.sequencer_strips(scene.sequence_editor)
        for strip in list(strips):
            strips.remove(strip)
    scene.render.fps, scene.render.fps_base = fps, 1.0
    scene.frame_start = 1


def write_clip(name, frames, seed=0, audio=None):
    path = pathlib.Path(WORK.name) / f"{name}.clip.json"
    vecs = support.make_clip(frames, seed)
    gesturegen.write_clip(str(path), vecs, fps=15.0, frame="dataset", audio=audio)
    return path, gesturegen.read_clip(str(path))["dir_vecs"]


def curves(obj):
    """The F-curves of the object's assigned action (and slot, where Actions are slotted)."""
    return compat.action_fcurves(obj.animation_data.action, obj.animation_data)


def quaternion_curves(obj):
    return [c for c in curves(obj) if c.data_path.endswith("rotation_quaternion")]


def sound_strips():
    return [s for s in compat.sequencer_strips(bpy.context.scene.sequence_editor) if s.type == "SOUND"]


class InstalledAddon(unittest.TestCase):
    def test_uses_the_module_packaged_in_the_zip(self):
        self.assertEqual(pathlib.Path(gesturegen.__file__).resolve().parent, INSTALLED)
        self.assertTrue(hasattr(bpy.ops.gesturegen, "generate"))
        self.assertIn("GESTUREGEN_PT_gesture", dir(bpy.types))

    def test_disable_and_enable_again(self):
        self.assertEqual(bpy.ops.preferences.addon_disable(module=support.ADDON_MODULE), {"FINISHED"})
        self.assertFalse(hasattr(bpy.types.Scene, "gesturegen"))
        self.assertNotIn("GESTUREGEN_PT_gesture", dir(bpy.types))
        self.assertEqual(bpy.ops.preferences.addon_enable(module=support.ADDON_MODULE), {"FINISHED"})
        self.assertTrue(hasattr(bpy.context.scene, "gesturegen"))
        prefs = bpy.context.preferences.addons[support.ADDON_MODULE].preferences
        self.assertEqual(prefs.default_model_path, "")

    def test_retarget_returns_w_first_views(self):
        arm = support.build_armature("views", support.mixamo_bones())
        from gesturegen_blender import rig_description
        rig = rig_description.describe(arm)
        # foreach_get's column-major matrices were transposed to mathutils' row order.
        np.testing.assert_allclose(rig["matrices"][3], np.array(arm.data.bones[3].matrix_local), atol=1e-6)
        clip = {"dir_vecs": support.make_clip(4), "fps": 15.0, "frame": "dataset"}
        rotations = gesturegen.retarget(clip, rig, "auto")
        arrays = list(rotations.values())
        self.assertTrue(all(a.shape == (4, 4) and a.dtype == np.float32 for a in arrays))
        self.assertIs(arrays[0].base, arrays[1].base)  # views of one buffer, no copies
        np.testing.assert_allclose(np.linalg.norm(arrays[0], axis=1), 1.0, atol=1e-5)
        # Bones the retargeting does not move are not returned (legs stay as they are).
        self.assertNotIn("mixamorig:LeftUpLeg", rotations)


class _Layout:
    """Stands in for a UILayout (headless Blender draws no UI): records the labels drawn."""

    def __init__(self, labels):
        self.labels = labels

    def label(self, text="", **_kwargs):
        self.labels.append(text)

    def operator(self, *_args, **_kwargs):
        return type("Properties", (), {})()

    def prop(self, data, name, **_kwargs):
        assert hasattr(data, name), name  # the panel only shows properties that exist

    def __getattr__(self, _name):  # column(), row(), box(), grid_flow(): nested layouts
        return lambda *args, **kwargs: _Layout(self.labels)


class Panel(unittest.TestCase):
    def test_shows_the_joints_auto_detect_matched(self):
        from gesturegen_blender import panel
        arm = support.build_armature("panel_mixamo", support.mixamo_bones())
        labels = []
        drawer = type("Drawer", (), {"layout": _Layout(labels)})()
        bpy.context.scene.gesturegen.bonemap = "AUTO"
        panel.GESTUREGEN_PT_gesture.draw(drawer, bpy.context)
        self.assertIn("Target: panel_mixamo", labels)
        # One "joint → bone" row per ted10 joint, and each field's full label on its own line.
        self.assertIn("l_elbow \u2192 mixamorig:LeftForeArm", labels)
        self.assertIn("nose \u2192 (none)", labels)
        self.assertEqual(len([label for label in labels if "\u2192" in label]), 10)
        for label in ("Audio", "Transcript", "Text", "Model", "Memory strength", "Clip", "Bone map"):
            self.assertIn(label, labels)

    def test_says_why_a_preset_does_not_fit(self):
        from gesturegen_blender import panel
        arm = support.build_armature("panel_rigify", support.rigify_bones())
        bpy.context.scene.gesturegen.bonemap = "mixamo"  # every preset is a choice in the panel
        labels = []
        panel.GESTUREGEN_PT_gesture.draw(type("Drawer", (), {"layout": _Layout(labels)})(), bpy.context)
        self.assertTrue(any("mixamorig:Spine" in label for label in labels), labels)
        mapping, problem = panel.matched_joints(arm, "mixamo", "")
        self.assertIsNone(mapping)
        self.assertIn("mixamorig:Spine", problem)
        bpy.context.scene.gesturegen.bonemap = "AUTO"
        mapping, problem = panel.matched_joints(arm, "AUTO", "")
        self.assertIsNone(problem)
        self.assertEqual(mapping["spine"], "DEF-spine.001")
        self.assertEqual(mapping["l_shoulder"], "DEF-upper_arm.L")


class ApplyClip(unittest.TestCase):
    def check_directions(self, arm, dir_vecs, scene_fps, start, step_clip, step_scene):
        bonemap = gesturegen.detect_bonemap([b.name for b in arm.data.bones])
        expected = support.expected_vectors(dir_vecs, arm, bonemap)
        rest = support.posed_vectors(arm, bonemap, start - 1)  # before the keys: still the first key
        worst, moved = 0.0, 0.0
        for k in range(0, len(dir_vecs), step_clip):
            posed = support.posed_vectors(arm, bonemap, start + (k // step_clip) * step_scene)
            for b, v in posed.items():
                worst = max(worst, support.angle_deg(v, expected[k, b]))
                moved = max(moved, support.angle_deg(v, rest[b]))
        self.assertLess(worst, TOLERANCE_DEG, f"{arm.name} at {scene_fps} fps")
        self.assertGreater(moved, 10.0, "the clip should visibly move the arms")  # not a still pose
        return worst

    def apply(self, arm, clip_path, **kwargs):
        # These cases check that the keys follow the clip's directions exactly, so the rule that
        # keeps hands out of the body (on by default; test_addon_rigify checks it) is off.
        kwargs.setdefault("body_collision", False)
        bpy.context.view_layer.objects.active = arm
        result = bpy.ops.gesturegen.generate(clip_path=str(clip_path), **kwargs)
        self.assertEqual(result, {"FINISHED"})
        return arm.animation_data.action

    def test_mixamo_at_30_fps_keys_cover_the_clip_and_follow_it(self):
        reset_scene(30)
        arm = support.build_armature("mixamo", support.mixamo_bones())
        clip_path, dir_vecs = write_clip("mixamo", 46, seed=1)
        action = self.apply(arm, clip_path)
        curves = quaternion_curves(arm)
        # spine, the head carrier, two clavicles, two upper arms, two forearms (retarget_solver.h)
        moved = {c.data_path.split('"')[1] for c in curves}
        self.assertEqual(len(curves), 4 * len(moved))
        for bone in ("Spine", "LeftShoulder", "LeftArm", "LeftForeArm", "RightShoulder", "RightArm",
                     "RightForeArm"):
            self.assertIn("mixamorig:" + bone, moved)
        self.assertIn(moved & {"mixamorig:Neck", "mixamorig:Head"}, ({"mixamorig:Neck"}, {"mixamorig:Head"}))
        frames = 1 + (46 - 1) * 2  # 45 clip intervals of 1/15 s at 30 fps
        for curve in curves:
            self.assertEqual(len(curve.keyframe_points), frames)
            self.assertEqual(curve.keyframe_points[0].co.x, 1)
            self.assertEqual(curve.keyframe_points[-1].co.x, frames)
            self.assertTrue(all(k.interpolation == "LINEAR" for k in curve.keyframe_points))
        self.assertEqual((bpy.context.scene.frame_start, bpy.context.scene.frame_end), (1, frames))
        self.assertEqual(bpy.context.scene.render.fps, 30)  # the scene's rate is kept
        worst = self.check_directions(arm, dir_vecs, 30, 1, 1, 2)
        print(f"mixamo 30 fps: worst exact-bone error {worst:.3f} deg")

    def test_rigify_like_at_24_fps_with_twist_bones(self):
        reset_scene(24)
        arm = support.build_armature("rigify", support.rigify_bones())
        clip_path, dir_vecs = write_clip("rigify", 61, seed=2)
        self.apply(arm, clip_path)
        # 24 and 15 fps meet every 1/3 s: scene frame 1 + 8m is clip frame 5m.
        worst = self.check_directions(arm, dir_vecs, 24, 1, 5, 8)
        print(f"rigify-like 24 fps: worst exact-bone error {worst:.3f} deg")
        self.assertNotIn('pose.bones["DEF-upper_arm.L.001"].rotation_quaternion',
                         {c.data_path for c in curves(arm)})

    def test_moved_armature_object_and_later_start_frame(self):
        reset_scene(15)
        bpy.context.scene.frame_start = 101
        arm = support.build_armature("moved", support.mixamo_bones(prefix=""), location=(3, -2, 0.5))
        arm.rotation_euler = (0, 0, 1.2)  # the object's transform does not change pose-bone space
        clip_path, dir_vecs = write_clip("moved", 20, seed=3)
        self.apply(arm, clip_path)
        self.check_directions(arm, dir_vecs, 15, 101, 1, 1)

    def test_sound_strip_at_the_start_and_range_to_the_speech(self):
        reset_scene(25)
        arm = support.build_armature("speech", support.mixamo_bones())
        wav = pathlib.Path(WORK.name) / "speech.wav"
        support.write_wav(wav, 3.0)
        clip_path, _ = write_clip("speech", 45, seed=4, audio="speech.wav")  # relative to the clip
        self.apply(arm, clip_path)
        strips = sound_strips()
        self.assertEqual(len(strips), 1)
        self.assertEqual(strips[0].frame_start, 1)
        self.assertEqual(pathlib.Path(bpy.path.abspath(strips[0].sound.filepath)).resolve(), wav.resolve())
        self.assertEqual(bpy.context.scene.frame_end, 75)  # 3 s of speech at 25 fps
        # Applying again replaces the strip and the action instead of piling them up.
        first = arm.animation_data.action.name
        self.apply(arm, clip_path, audio_path=str(wav))
        self.assertEqual(len(sound_strips()), 1)
        self.assertEqual(arm.animation_data.action.name, first)  # the old one was removed, the name kept
        self.assertEqual([a.name for a in bpy.data.actions], [first])

    def test_export_gltf_through_gesturegen(self):
        reset_scene(30)
        arm = support.build_armature("export", support.mixamo_bones())
        support.skin_mesh(arm)
        clip_path, dir_vecs = write_clip("export", 31, seed=5)
        self.apply(arm, clip_path)
        bpy.context.view_layer.objects.active = arm
        bpy.context.scene.frame_set(30)  # posed: the export must still carry the rest pose as nodes
        out = pathlib.Path(WORK.name) / "export.glb"
        self.assertEqual(bpy.ops.gesturegen.export_gltf(filepath=str(out)), {"FINISHED"})
        data = out.read_bytes()
        magic, _version, _length = struct.unpack_from("<4sII", data, 0)
        self.assertEqual(magic, b"glTF")
        chunk_length, _ = struct.unpack_from("<II", data, 12)
        document = json.loads(data[20:20 + chunk_length])
        animation = document["animations"][-1]
        self.assertEqual(animation["name"], arm.animation_data.action.name)
        rotated = {document["nodes"][c["target"]["node"]]["name"] for c in animation["channels"]}
        self.assertIn("mixamorig:LeftForeArm", rotated)
        keys = document["accessors"][animation["samplers"][0]["input"]]
        self.assertEqual(keys["count"], 61)  # 30 s⁻¹ over the clip's 2 s
        self.assertAlmostEqual(keys["max"][0], 2.0, places=4)

        # Round trip: Blender's glTF importer reads the file back (glTF +Y up → Blender +Z up),
        # and its FK of the imported animation follows the clip like the original keys did.
        before = set(bpy.data.objects)
        self.assertEqual(compat.import_gltf(str(out), import_shading="SMOOTH"), {"FINISHED"})
        imported = [o for o in bpy.data.objects if o not in before and o.type == "ARMATURE"][0]
        imported_curves = curves(imported)
        first = min(c.keyframe_points[0].co.x for c in imported_curves)
        self.assertEqual(len(imported_curves[0].keyframe_points), 61)
        self.check_directions(imported, dir_vecs, 30, int(round(first)), 1, 2)


class Undo(unittest.TestCase):
    """Generate is one undo step (bl_options UNDO): Edit > Undo brings the previous gesture back.
    Headless Blender starts with undo off until a first ed.undo_push() (its own message says
    so); a window (headless Blender has one, without pixels) is the context undo runs in; and
    the operator is called as a button calls it, with undo (bpy.ops' second argument: a plain
    script call records no undo step)."""

    def first_curve_values(self, name):
        arm = bpy.data.objects[name]  # undo reloads the data: look it up again
        curve = quaternion_curves(arm)[0]
        values = np.empty(2 * len(curve.keyframe_points), dtype=np.float32)
        curve.keyframe_points.foreach_get("co", values)
        return arm.animation_data.action.name, values[1::2].copy()

    def test_undo_restores_the_previous_gesture(self):
        reset_scene(30)
        support.build_armature("undo", support.mixamo_bones())
        first_clip, _ = write_clip("undo_first", 20, seed=8)
        second_clip, _ = write_clip("undo_second", 26, seed=9)
        window = bpy.context.window_manager.windows[0]
        with bpy.context.temp_override(window=window):
            bpy.ops.ed.undo_push(message="start")
            bpy.context.view_layer.objects.active = bpy.data.objects["undo"]
            self.assertEqual(bpy.ops.gesturegen.generate("EXEC_DEFAULT", True, clip_path=str(first_clip)),
                             {"FINISHED"})
            first = self.first_curve_values("undo")
            bpy.context.view_layer.objects.active = bpy.data.objects["undo"]
            self.assertEqual(bpy.ops.gesturegen.generate("EXEC_DEFAULT", True, clip_path=str(second_clip)),
                             {"FINISHED"})
            second = self.first_curve_values("undo")
            self.assertNotEqual(len(first[1]), len(second[1]))
            self.assertEqual(bpy.ops.ed.undo(), {"FINISHED"})
        restored = self.first_curve_values("undo")
        self.assertEqual(restored[0], first[0])
        np.testing.assert_array_equal(restored[1], first[1])


class Timing(unittest.TestCase):
    def test_sixty_second_clip(self):
        reset_scene(30)
        arm = support.build_armature("timing", support.mixamo_bones())
        clip_path, _ = write_clip("sixty", 900, seed=6)
        bpy.context.view_layer.objects.active = arm
        began = time.perf_counter()
        self.assertEqual(bpy.ops.gesturegen.generate(clip_path=str(clip_path)), {"FINISHED"})
        seconds = time.perf_counter() - began
        keys = sum(len(c.keyframe_points) for c in curves(arm))
        frames = len(curves(arm)[0].keyframe_points)
        self.assertEqual(frames, 1 + 899 * 2)
        print("keys written through " + ("the slotted-action API (slot, layer, strip, channel bag)"
                                         if compat.has_slotted_actions()
                                         else "Action.fcurves: this Blender has no slotted actions"))
        print(f"TIMING apply 60 s clip (900 clip frames → {frames} scene frames at 30 fps, {keys} keys, "
              f"{len(curves(arm))} curves) in Blender {bpy.app.version_string}: {seconds:.3f} s")


@unittest.skipUnless((support.SOURCE_DIR / "assets" / "rigs" / "default.glb").is_file(),
                     "assets/rigs/default.glb not made yet (gesturegen rig make-default)")
class DefaultCharacter(unittest.TestCase):
    def check_bones_inside_the_body(self, arm, meshes):
        """Points along every bone (a quarter, half, three quarters, the tail) lie inside the
        mesh: the closest surface point's normal points away from them. The importer's own
        guess has the arm and hand bones poking out sideways."""
        self.assertEqual(len(meshes), 1)
        mesh = meshes[0]
        to_mesh = mesh.matrix_world.inverted() @ arm.matrix_world
        outside = []
        for bone in arm.data.bones:
            for fraction in (0.25, 0.5, 0.75, 1.0):
                point = to_mesh @ bone.head_local.lerp(bone.tail_local, fraction)
                found, surface, normal, _ = mesh.closest_point_on_mesh(point)
                self.assertTrue(found)
                if (surface - point).dot(normal) <= 0:
                    outside.append((bone.name, fraction))
        self.assertEqual(outside, [])
        self.assertGreater(arm.data.bones["hand.L"].length, 0.05)  # a hand, not a dot

    def test_add_and_animate_the_default_character(self):
        reset_scene(30)
        self.assertEqual(bpy.ops.gesturegen.add_default_character(), {"FINISHED"})
        arm = bpy.context.view_layer.objects.active
        self.assertEqual(arm.type, "ARMATURE")
        self.assertTrue(any(o.type == "MESH" for o in bpy.data.objects))
        self.check_bones_inside_the_body(arm, [o for o in bpy.data.objects if o.type == "MESH"])
        clip_path, dir_vecs = write_clip("default", 31, seed=7)
        self.assertEqual(bpy.ops.gesturegen.generate(clip_path=str(clip_path), bonemap="default",
                                                        body_collision=False), {"FINISHED"})
        bonemap = gesturegen.default_bonemap_presets()["default"]
        expected = support.expected_vectors(dir_vecs, arm, bonemap)
        for k in range(0, 31, 3):
            for b, v in support.posed_vectors(arm, bonemap, 1 + 2 * k).items():
                self.assertLess(support.angle_deg(v, expected[k, b]), TOLERANCE_DEG)


if __name__ == "__main__":
    support.run(InstalledAddon, Panel, ApplyClip, Undo, Timing, DefaultCharacter)
