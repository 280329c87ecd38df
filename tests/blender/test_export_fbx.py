"""FBX out, checked by reading the FBX back with Blender's FBX importer and comparing Blender's FK
of the imported animation (pose-bone heads per frame) with the clip's vectors, in the armature's
body frame (test_addon_support's docstring):
- `gesturegen export-fbx --clip C --rig default --out X.fbx --fps 30` (headless Blender writes it);
  a missing Blender is a clear error, exit code 2;
- the add-on's "Export FBX" button (bpy.ops.gesturegen.export_fbx) on a Mixamo-named armature it
  has animated.
Body collision is off in both, so the arms must follow the clip exactly."""
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_addon_support as support  # noqa: E402

TOLERANCE_DEG = 1.5
WORK = tempfile.TemporaryDirectory(prefix="gesturegen-fbx-test-")
INSTALLED = support.install_addon(WORK.name)
from gesturegen_blender import native  # noqa: E402

gesturegen = native.module()
CLI = os.environ.get("GESTUREGEN_CLI", str(support.BUILD_DIR / "bin" / "gesturegen"))
HAS_EXPORT_FBX = "export-fbx" in subprocess.run([CLI, "--help"], capture_output=True, text=True).stdout
DEFAULT_MAP = {"spine": "spine_01", "neck": "neck", "l_shoulder": "upper_arm.L", "l_elbow": "forearm.L",
               "l_wrist": "hand.L", "r_shoulder": "upper_arm.R", "r_elbow": "forearm.R", "r_wrist": "hand.R"}
MIXAMO_MAP = {k: "mixamorig:" + v for k, v in {
    "spine": "Spine", "neck": "Neck", "l_shoulder": "LeftArm", "l_elbow": "LeftForeArm", "l_wrist": "LeftHand",
    "r_shoulder": "RightArm", "r_elbow": "RightForeArm", "r_wrist": "RightHand"}.items()}


def clear_scene(fps):
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    for collection in (bpy.data.actions, bpy.data.armatures, bpy.data.meshes):
        for item in list(collection):
            collection.remove(item)
    bpy.context.scene.render.fps, bpy.context.scene.render.fps_base = fps, 1.0
    bpy.context.scene.frame_start = 1


def import_fbx(path):
    """The FBX's armature. Its keys sit at the exported scene frames' times (frame / fps s);
    anim_offset=0 stops the importer adding its default one frame, so frames line up."""
    before = set(bpy.data.objects)
    assert bpy.ops.import_scene.fbx(filepath=str(path), anim_offset=0.0) == {"FINISHED"}
    return next(obj for obj in bpy.data.objects if obj not in before and obj.type == "ARMATURE")


def worst_error(armature, bonemap, dir_vecs, scene_frames_per_clip_frame, clip_frames, first_frame=1):
    """Largest angle (degrees) between Blender's FK of the imported animation and the clip."""
    expected = support.expected_vectors(dir_vecs, armature, bonemap)
    worst = 0.0
    for c in clip_frames:
        posed = support.posed_vectors(armature, bonemap, first_frame + scene_frames_per_clip_frame * c)
        for bone, vector in posed.items():
            worst = max(worst, support.angle_deg(vector, expected[c, bone]))
    return worst


class FbxOut(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.clip = pathlib.Path(WORK.name) / "talk.clip.json"
        gesturegen.write_clip(str(cls.clip), support.make_clip(31, seed=21), fps=15.0, frame="dataset")
        cls.dir_vecs = gesturegen.read_clip(str(cls.clip))["dir_vecs"]

    @unittest.skipUnless(HAS_EXPORT_FBX, "this gesturegen has no export-fbx")
    def test_cli_export_fbx_reads_back_as_the_clip(self):
        out = pathlib.Path(WORK.name) / "default.fbx"
        result = subprocess.run([CLI, "export-fbx", "--clip", str(self.clip), "--rig", "default", "--out", str(out),
                                 "--fps", "30", "--no-body-collision"], capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertIn("61 frames at 30 fps", result.stdout)
        clear_scene(30)
        armature = import_fbx(out)
        self.assertIsNotNone(armature.animation_data and armature.animation_data.action)
        # The clip's own times, as in the glTF and BVH outputs: key k at k / 30 s, so frames 0–60
        # read back without the importer's offset.
        self.assertEqual(tuple(round(f) for f in armature.animation_data.action.frame_range), (0, 60))
        worst = worst_error(armature, DEFAULT_MAP, self.dir_vecs, 2, range(0, 31, 2), first_frame=0)
        print(f"FBX CLI round trip (default character, 30 fps): worst {worst:.5f} deg")
        self.assertLess(worst, TOLERANCE_DEG)
        meshes = [o for o in bpy.data.objects if o.type == "MESH"]
        self.assertTrue(any(any(m.type == "ARMATURE" for m in o.modifiers) for o in meshes))  # the skin came along

    @unittest.skipUnless(HAS_EXPORT_FBX, "this gesturegen has no export-fbx")
    def test_cli_without_blender_says_so(self):
        out = pathlib.Path(WORK.name) / "none.fbx"
        result = subprocess.run([CLI, "export-fbx", "--clip", str(self.clip), "--out", str(out),
                                 "--blender", "/nonexistent/blender"], capture_output=True, text=True)
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn("Blender was not found", result.stderr)
        self.assertFalse(out.exists())

    def test_export_fbx_button(self):
        clear_scene(24)
        armature = support.build_armature("Armature", support.mixamo_bones())
        support.skin_mesh(armature)
        bpy.context.view_layer.objects.active = armature
        self.assertEqual(bpy.ops.gesturegen.generate(clip_path=str(self.clip), body_collision=False), {"FINISHED"})
        out = pathlib.Path(WORK.name) / "button.fbx"
        self.assertEqual(bpy.ops.gesturegen.export_fbx(filepath=str(out)), {"FINISHED"})
        self.assertTrue(out.is_file())
        with self.assertRaisesRegex(RuntimeError, "must end in .fbx"):  # the operator's ERROR report
            bpy.ops.gesturegen.export_fbx(filepath=str(out.with_suffix(".obj")))
        clear_scene(24)
        imported = import_fbx(out)
        self.assertEqual(tuple(round(f) for f in imported.animation_data.action.frame_range), (1, 49))
        # 24 fps scene, 15 fps clip: clip frame c is at scene frame 1 + 1.6 c, a keyed frame when c % 5 == 0.
        expected = support.expected_vectors(self.dir_vecs, imported, MIXAMO_MAP)
        worst = 0.0
        for c in range(0, 31, 5):
            for bone, vector in support.posed_vectors(imported, MIXAMO_MAP, 1 + 8 * c // 5).items():
                worst = max(worst, support.angle_deg(vector, expected[c, bone]))
        print(f"FBX button round trip (Mixamo-named armature, 24 fps): worst {worst:.5f} deg")
        self.assertLess(worst, TOLERANCE_DEG)


if __name__ == "__main__":
    support.run(FbxOut)
