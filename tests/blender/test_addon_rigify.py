"""A generated Rigify rig, as a new user makes one: Blender's human metarig, Generate Rig, a skinned
body; then bpy.ops.gesturegen.generate on the rig. The add-on must recognise the rig by its own
data (rig_id), key the FK controls with the arms switched to FK, and the EVALUATED deform bones
(Blender's constraints and drivers doing their work) must point the arms along the clip within 3°
at sampled frames, and one undo restores the rig as it was (undo as test_addon_apply.py's Undo
case drives it: a first ed.undo_push, the window headless Blender has, the operator called with
undo as a button calls it). Frames: see test_addon_support's docstring.

Blender 3.4's human metarig carries the legacy face rig, which fails to generate here ("ORG-nose
not found"); the test removes the face bones first, as a user would to get a body rig.

Also: the metarig itself and a deform-only copy keep working (keyed on their own bones)."""
import math
import os
import pathlib
import sys
import tempfile
import time
import unittest

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_addon_support as support  # noqa: E402

TOLERANCE_DEG = 3.0
WORK = tempfile.TemporaryDirectory(prefix="gesturegen-rigify-test-")
INSTALLED = support.install_addon(WORK.name)
from gesturegen_blender import compat, native  # noqa: E402

gesturegen = native.module()
ARM_BONES = {4: ("DEF-upper_arm.L", "DEF-forearm.L"), 5: ("DEF-forearm.L", "DEF-hand.L"),
             7: ("DEF-upper_arm.R", "DEF-forearm.R"), 8: ("DEF-forearm.R", "DEF-hand.R")}
DEFORM_MAP = {"spine": "DEF-spine.001", "neck": "DEF-spine.004", "l_shoulder": "DEF-upper_arm.L",
              "r_shoulder": "DEF-upper_arm.R"}


def reset_scene(fps=24):
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    for action in list(bpy.data.actions):
        bpy.data.actions.remove(action)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = fps, 1.0
    scene.frame_start = 1


def human_metarig():
    """Blender's human metarig without its face bones."""
    bpy.ops.object.armature_human_metarig_add()
    metarig = bpy.context.active_object
    bpy.ops.object.mode_set(mode="EDIT")
    bones = metarig.data.edit_bones
    face = bones.get("face")
    if face is not None:
        for bone in [face] + list(face.children_recursive):
            bones.remove(bone)
    bpy.ops.object.mode_set(mode="OBJECT")
    return metarig


def generate_rigify(metarig):
    bpy.context.view_layer.objects.active = metarig
    assert bpy.ops.pose.rigify_generate() == {"FINISHED"}
    rig = bpy.context.active_object
    assert rig is not metarig and rig.type == "ARMATURE"
    return rig


# A body of capsule-like tubes around the deform bones (radius in metres), each vertex weighted
# fully to its bone: a skinned character whose torso the arms can reach.
BODY = {"DEF-spine": 0.16, "DEF-spine.001": 0.16, "DEF-spine.002": 0.17, "DEF-spine.003": 0.17,
        "DEF-spine.004": 0.05, "DEF-spine.005": 0.05, "DEF-spine.006": 0.1}
for _s in ("L", "R"):
    BODY.update({f"DEF-upper_arm.{_s}": 0.05, f"DEF-upper_arm.{_s}.001": 0.045, f"DEF-forearm.{_s}": 0.04,
                 f"DEF-forearm.{_s}.001": 0.035, f"DEF-hand.{_s}": 0.03, f"DEF-thigh.{_s}": 0.08,
                 f"DEF-shin.{_s}": 0.06})


def skinned_body(rig):
    verts, faces, groups = [], [], {}
    ring = 10
    for name, radius in BODY.items():
        bone = rig.data.bones.get(name)
        if bone is None:
            continue
        head, tail = np.array(bone.head_local), np.array(bone.tail_local)
        axis = (tail - head) / np.linalg.norm(tail - head)
        a = np.cross(axis, [0.0, 0.0, 1.0] if abs(axis[2]) < 0.9 else [1.0, 0.0, 0.0])
        a /= np.linalg.norm(a)
        b = np.cross(axis, a)
        base = len(verts)
        for t in (0.0, 1.0):
            centre = head + t * (tail - head)
            for k in range(ring):
                angle = 2 * math.pi * k / ring
                verts.append(tuple(centre + radius * (math.cos(angle) * a + math.sin(angle) * b)))
        for k in range(ring):
            n = (k + 1) % ring
            faces.append((base + k, base + n, base + ring + n, base + ring + k))
        faces.append(tuple(base + k for k in reversed(range(ring))))
        faces.append(tuple(base + ring + k for k in range(ring)))
        groups[name] = list(range(base, base + 2 * ring))
    mesh = bpy.data.meshes.new("body")
    mesh.from_pydata(verts, [], faces)
    body = bpy.data.objects.new("body", mesh)
    bpy.context.scene.collection.objects.link(body)
    body.parent = rig
    for name, indices in groups.items():
        body.vertex_groups.new(name=name).add(indices, 1.0, "REPLACE")
    body.modifiers.new("Armature", "ARMATURE").object = rig
    return body


def write_clip(name, frames, seed=3):
    path = pathlib.Path(WORK.name) / f"{name}.clip.json"
    gesturegen.write_clip(str(path), support.make_clip(frames, seed), fps=15.0, frame="dataset")
    return path, gesturegen.read_clip(str(path))["dir_vecs"]


def expected_arm_vectors(rig, dir_vecs):
    """The clip's arm vectors in armature space, body frame read off the DEF bones' rest heads."""
    return support.expected_vectors(dir_vecs, rig, DEFORM_MAP)


def evaluated_direction(rig, parent, child):
    pose = rig.pose.bones
    v = np.array(pose[child].head) - np.array(pose[parent].head)
    return v / np.linalg.norm(v)


def clip_time_frames(scene_frames, fps):
    """(scene frame, clip frame) pairs where a scene frame lands on a clip frame (15 fps clip)."""
    pairs = []
    for i in scene_frames:
        t = i / fps * 15.0
        if abs(t - round(t)) < 1e-6:
            pairs.append((1 + i, int(round(t))))
    return pairs


def worst_arm_error(rig, dir_vecs, fps, frames):
    expected = expected_arm_vectors(rig, dir_vecs)
    worst = 0.0
    for scene_frame, clip_frame in clip_time_frames(frames, fps):
        bpy.context.scene.frame_set(scene_frame)
        for b, (parent, child) in ARM_BONES.items():
            worst = max(worst, support.angle_deg(evaluated_direction(rig, parent, child), expected[clip_frame, b]))
    return worst


class RigifyControlRig(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        reset_scene(fps=30)
        assert bpy.ops.preferences.addon_enable(module="rigify") == {"FINISHED"}
        cls.metarig = human_metarig()
        cls.metarig_name = cls.metarig.name
        cls.rig = generate_rigify(cls.metarig)
        cls.body = skinned_body(cls.rig)
        cls.metarig.hide_set(True)
        bpy.context.view_layer.objects.active = cls.rig
        cls.rig.select_set(True)

    def test_recognised_by_its_rig_id_not_its_name(self):
        from gesturegen_blender import control_rig
        self.assertIsNotNone(self.rig.data.get("rig_id"))
        self.assertTrue(control_rig.is_generated_rigify(self.rig))
        self.assertFalse(control_rig.is_generated_rigify(self.metarig))
        # The DEF chains hang from ORG bones: the deform description re-links them.
        from gesturegen_blender import rig_description
        rig = rig_description.describe(self.rig, deform_only=True)
        parents = dict(zip(rig["names"], rig["parents"]))
        self.assertEqual(parents["DEF-upper_arm.L"], "DEF-shoulder.L")
        self.assertEqual(parents["DEF-shoulder.L"], "DEF-spine.003")
        self.assertEqual(self.rig.data.bones["DEF-upper_arm.L"].parent.name, "ORG-shoulder.L")

    def test_generate_keys_the_fk_controls_and_the_deform_bones_follow_the_clip(self):
        bpy.context.view_layer.objects.active = self.rig
        fps = bpy.context.scene.render.fps
        path, dir_vecs = write_clip("rigify", 24)
        began = time.perf_counter()
        result = bpy.ops.gesturegen.generate(clip_path=str(path), body_collision=False)
        seconds = time.perf_counter() - began
        self.assertEqual(result, {"FINISHED"})
        curves = compat.action_fcurves(self.rig.animation_data.action, self.rig.animation_data)
        keyed = {c.data_path.split('"')[1] for c in curves if c.data_path.startswith("pose.bones")}
        for control in ("chest", "neck", "head", "shoulder.L", "upper_arm_fk.L", "forearm_fk.L", "hand_fk.L",
                        "upper_arm_fk.R", "forearm_fk.R"):
            self.assertIn(control, keyed)
        self.assertFalse(any(name.startswith(("DEF-", "ORG-", "MCH-")) for name in keyed), keyed)
        switch = next((c for c in curves if c.data_path == 'pose.bones["upper_arm_parent.L"]["IK_FK"]'), None)
        self.assertIsNotNone(switch)
        self.assertEqual(switch.evaluate(5), 1.0)  # FK for the animation
        frames = int(round(23 / 15 * fps)) + 1
        worst = worst_arm_error(self.rig, dir_vecs, fps, range(frames))
        print(f"RIGIFY evaluated DEF arm directions vs clip: worst {worst:.4f} deg over "
              f"{len(clip_time_frames(range(frames), fps))} frames; generate took {seconds:.1f} s")
        self.assertLess(worst, TOLERANCE_DEG)

    def test_with_body_collision_the_deform_bones_follow_the_retargeting(self):
        """Collision on (the default): the evaluated deform bones are where gesturegen's own
        retargeting of the deform skeleton (with the body mesh) puts them."""
        from gesturegen_blender import rig_description
        bpy.context.view_layer.objects.active = self.rig
        path, _ = write_clip("rigify_collide", 12, seed=5)
        self.assertEqual(bpy.ops.gesturegen.generate(clip_path=str(path)), {"FINISHED"})
        fps = bpy.context.scene.render.fps
        rig = rig_description.describe(self.rig, deform_only=True, with_mesh=True)
        self.assertIn("mesh", rig)
        joints = {k: v for k, v in gesturegen.read_bonemap("rigify")["joints"].items() if v}
        targets = gesturegen.retarget_armature_space(str(path), rig, joints, fps=float(fps))
        index = {n: i for i, n in enumerate(targets["names"])}
        worst = 0.0
        for k in range(0, targets["matrices"].shape[0], 3):
            bpy.context.scene.frame_set(1 + k)
            m = targets["matrices"][k]
            for _b, (parent, child) in ARM_BONES.items():
                want = m[index[child]][:3, 3] - m[index[parent]][:3, 3]
                worst = max(worst, support.angle_deg(evaluated_direction(self.rig, parent, child), want))
        print(f"RIGIFY with collision: worst {worst:.4f} deg from the retargeted deform skeleton")
        self.assertLess(worst, TOLERANCE_DEG)

    def test_one_undo_restores_the_rig(self):
        def state(name):
            rig = bpy.data.objects[name]  # undo reloads the data: look it up again
            curves = compat.action_fcurves(rig.animation_data.action, rig.animation_data)
            curve = next(c for c in curves if c.data_path == 'pose.bones["upper_arm_fk.L"].rotation_quaternion')
            values = np.empty(2 * len(curve.keyframe_points), dtype=np.float32)
            curve.keyframe_points.foreach_get("co", values)
            return values[1::2].copy(), rig.pose.bones["upper_arm_parent.L"]["IK_FK"]

        name = self.rig.name
        first, _ = write_clip("rigify_undo_first", 8, seed=7)
        second, _ = write_clip("rigify_undo_second", 11, seed=8)
        with bpy.context.temp_override(window=bpy.context.window_manager.windows[0]):
            bpy.ops.ed.undo_push(message="start")
            bpy.context.view_layer.objects.active = bpy.data.objects[name]
            self.assertEqual(bpy.ops.gesturegen.generate("EXEC_DEFAULT", True, clip_path=str(first)), {"FINISHED"})
            before = state(name)
            bpy.context.view_layer.objects.active = bpy.data.objects[name]
            self.assertEqual(bpy.ops.gesturegen.generate("EXEC_DEFAULT", True, clip_path=str(second)), {"FINISHED"})
            self.assertNotEqual(len(state(name)[0]), len(before[0]))
            self.assertEqual(bpy.ops.ed.undo(), {"FINISHED"})
        after = state(name)
        np.testing.assert_array_equal(after[0], before[0])
        self.assertEqual(after[1], before[1])
        type(self).rig = bpy.data.objects[name]
        type(self).metarig = bpy.data.objects[self.metarig_name]

    def test_zz_metarig_and_deform_only_rigs_still_key_their_own_bones(self):
        metarig = bpy.data.objects[self.metarig.name]
        metarig.hide_set(False)
        bpy.context.view_layer.objects.active = metarig
        path, dir_vecs = write_clip("metarig", 8)
        self.assertEqual(bpy.ops.gesturegen.generate(clip_path=str(path), body_collision=False), {"FINISHED"})
        keyed = {c.data_path.split('"')[1] for c in compat.action_fcurves(metarig.animation_data.action,
                                                                         metarig.animation_data)}
        self.assertIn("upper_arm.L", keyed)
        fps = bpy.context.scene.render.fps
        bonemap = {"spine": "spine.001", "neck": "spine.004", "l_shoulder": "upper_arm.L", "r_shoulder": "upper_arm.R"}
        expected = support.expected_vectors(dir_vecs, metarig, bonemap)
        worst = 0.0
        for scene_frame, clip_frame in clip_time_frames(range(8), fps):
            bpy.context.scene.frame_set(scene_frame)
            v = evaluated_direction(metarig, "upper_arm.L", "forearm.L")
            worst = max(worst, support.angle_deg(v, expected[clip_frame, 4]))
        self.assertLess(worst, 0.01)

        deform_only = support.build_armature("def_only", support.rigify_bones())
        self.assertEqual(bpy.ops.gesturegen.generate(clip_path=str(path), body_collision=False), {"FINISHED"})
        keyed = {c.data_path.split('"')[1] for c in compat.action_fcurves(deform_only.animation_data.action,
                                                                         deform_only.animation_data)}
        self.assertIn("DEF-upper_arm.L", keyed)


if __name__ == "__main__":
    support.run(RigifyControlRig)
