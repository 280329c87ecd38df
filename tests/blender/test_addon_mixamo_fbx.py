"""Mixamo characters reach Blender through FBX. A Mixamo-named skeleton ("mixamorig:" names,
centimetre bones, the armature object turned 90° about X and scaled 0.01 — how Blender's FBX
importer brings a Mixamo download in) is built here, written with Blender's own FBX exporter with a
skinned mesh, and read back with Blender's FBX importer, both with the importer's default bone
axes and with "automatic bone orientation". The add-on must find the bones by name and Blender's FK
of its keys must point the spine and arms along the clip. Frames: test_addon_support's docstring."""
import math
import os
import pathlib
import sys
import tempfile
import unittest

import bpy
import numpy as np
from mathutils import Matrix

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_addon_support as support  # noqa: E402

TOLERANCE_DEG = 1.5
WORK = tempfile.TemporaryDirectory(prefix="gesturegen-mixamo-fbx-")
INSTALLED = support.install_addon(WORK.name)
from gesturegen_blender import native  # noqa: E402

gesturegen = native.module()
MIXAMO_MAP = {"spine": "mixamorig:Spine", "neck": "mixamorig:Neck", "l_shoulder": "mixamorig:LeftArm",
              "l_elbow": "mixamorig:LeftForeArm", "l_wrist": "mixamorig:LeftHand", "r_shoulder": "mixamorig:RightArm",
              "r_elbow": "mixamorig:RightForeArm", "r_wrist": "mixamorig:RightHand"}


def clear_scene():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    for collection in (bpy.data.actions, bpy.data.armatures, bpy.data.meshes):
        for item in list(collection):
            collection.remove(item)
    bpy.context.scene.render.fps, bpy.context.scene.render.fps_base = 30, 1.0
    bpy.context.scene.frame_start = 1


def mixamo_fbx(path):
    """Writes a Mixamo-like character with Blender's FBX exporter."""
    clear_scene()
    armature = support.build_armature("Armature", support.mixamo_bones())
    # Centimetres, Y up in armature space, the object turning it upright: as a Mixamo import is.
    armature.data.transform(Matrix.Rotation(-math.pi / 2, 4, "X") @ Matrix.Scale(100, 4))
    armature.rotation_euler = (math.pi / 2, 0, 0)
    armature.scale = (0.01, 0.01, 0.01)
    mesh = support.skin_mesh(armature)
    bpy.context.view_layer.update()
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj in (armature, mesh))
    bpy.context.view_layer.objects.active = armature
    assert bpy.ops.export_scene.fbx(filepath=str(path), use_selection=True, add_leaf_bones=False,
                                    bake_anim=False) == {"FINISHED"}


class MixamoThroughFbx(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.fbx = pathlib.Path(WORK.name) / "mixamo.fbx"
        mixamo_fbx(cls.fbx)
        cls.clip = pathlib.Path(WORK.name) / "talk.clip.json"
        gesturegen.write_clip(str(cls.clip), support.make_clip(30, seed=11), fps=15.0, frame="dataset")
        cls.dir_vecs = gesturegen.read_clip(str(cls.clip))["dir_vecs"]

    def _import_and_generate(self, automatic_bone_orientation):
        clear_scene()
        assert bpy.ops.import_scene.fbx(filepath=str(self.fbx),
                                        automatic_bone_orientation=automatic_bone_orientation) == {"FINISHED"}
        armature = next(obj for obj in bpy.context.scene.objects if obj.type == "ARMATURE")
        self.assertIn("mixamorig:LeftForeArm", armature.data.bones)
        bpy.context.view_layer.objects.active = armature
        detected = gesturegen.detect_bonemap([b.name for b in armature.data.bones])
        self.assertEqual({k: detected[k] for k in MIXAMO_MAP}, MIXAMO_MAP)
        self.assertEqual(bpy.ops.gesturegen.generate(clip_path=str(self.clip), body_collision=False), {"FINISHED"})
        expected = support.expected_vectors(self.dir_vecs, armature, MIXAMO_MAP)
        worst = 0.0
        for clip_frame in range(0, 30, 3):
            posed = support.posed_vectors(armature, MIXAMO_MAP, 1 + 2 * clip_frame)  # 30 fps scene, 15 fps clip
            for bone, vector in posed.items():
                worst = max(worst, support.angle_deg(vector, expected[clip_frame, bone]))
        return armature, worst

    def test_default_bone_axes(self):
        armature, worst = self._import_and_generate(False)
        print(f"MIXAMO FBX (importer's default bone axes): worst {worst:.5f} deg; armature object "
              f"rotation {tuple(round(math.degrees(a), 1) for a in armature.rotation_euler)}, scale "
              f"{tuple(round(s, 4) for s in armature.scale)}")
        self.assertLess(worst, TOLERANCE_DEG)

    def test_automatic_bone_orientation(self):
        _armature, worst = self._import_and_generate(True)
        print(f"MIXAMO FBX (automatic bone orientation): worst {worst:.5f} deg")
        self.assertLess(worst, TOLERANCE_DEG)


if __name__ == "__main__":
    support.run(MixamoThroughFbx)
