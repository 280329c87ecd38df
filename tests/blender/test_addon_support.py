"""Helpers for the add-on tests (imported by test_addon_*.py) — run on its own it checks the
helpers themselves: the armatures it builds are the humanoids their names say.

Frames used here (each conversion written where it happens):
  clip vectors   dataset frame: up −y, the body faces +z, the character's left is −x.
  Blender        armature space, Z up; the test characters face −Y, their left is +X.
The retargeting maps body frame to body frame: a clip vector v (dataset) lands in armature space
as  B_rig · B_clip^T · v, with B = [left | up | forward] column matrices, forward = left × up,
B_rig read from the armature's REST pose (up: spine joint → neck joint; left: right shoulder
joint → left shoulder joint, made orthogonal to up) — computed here independently of the add-on.
"""
import importlib
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import unittest
import wave

import bpy
import numpy as np

# Where the source, the build and the ted10 mean pose are: the integration tests' helpers, shared.
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "integration"))
from gesturegen_testing import BUILD_DIR, MEAN_DIR_VEC, SOURCE_DIR  # noqa: E402,F401

# ted10 bones (parent joint, child joint) whose world direction the retargeting makes exact.
EXACT_BONES = {0: ("spine", "neck"), 4: ("l_shoulder", "l_elbow"), 5: ("l_elbow", "l_wrist"),
               7: ("r_shoulder", "r_elbow"), 8: ("r_elbow", "r_wrist")}
DATASET_BODY = np.array([[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]).T  # columns left, up, forward


def make_clip(frames, seed=0):
    """Smoothly varying unit dir-vecs around the mean pose, (frames, 9, 3) float32, dataset frame."""
    rng = np.random.default_rng(seed)
    t = np.arange(frames)[:, None, None] / 15.0
    phase = rng.uniform(0, 2 * math.pi, size=(1, 9, 3))
    rate = rng.uniform(0.3, 1.2, size=(1, 9, 3))
    mean = MEAN_DIR_VEC / np.linalg.norm(MEAN_DIR_VEC, axis=1, keepdims=True)  # DESIGN's are not all unit
    vecs = mean[None] + 0.45 * np.sin(2 * math.pi * rate * t + phase)
    vecs /= np.linalg.norm(vecs, axis=2, keepdims=True)
    return vecs.astype(np.float32)


def write_wav(path, seconds, rate=16000):
    samples = (0.2 * np.sin(2 * math.pi * 220 * np.arange(int(seconds * rate)) / rate) * 32767).astype("<i2")
    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(rate)
        out.writeframes(samples.tobytes())


FLITE_SENTENCE = "We point over there, and then we come back home to sit by a warm fire."


def flite_speech(sentence, wav):
    """flite's voice saying `sentence`, written to `wav`: the voice PocketSphinx's recogniser
    understands (it hears little of espeak-ng's). A clean root has no flite; there the runner
    (tests/clean_root/run_journey.py) speaks outside and $GESTUREGEN_FLITE_SPEECH names its WAV,
    with the sentence it says beside it (.txt)."""
    made = os.environ.get("GESTUREGEN_FLITE_SPEECH")
    if made:
        said = pathlib.Path(made).with_suffix(".txt").read_text()
        assert said == sentence, f"{made} says {said!r}, not {sentence!r}"
        shutil.copyfile(made, wav)
    else:
        subprocess.run(["flite", "-voice", "awb", "-t", sentence, "-o", str(wav)], check=True)


def package_addon(folder):
    """The zip scripts/package_addon.sh makes: the one ctest's fixture addon.package made
    ($GESTUREGEN_ADDON_ZIP), else (a test run by hand) one packaged into `folder` now."""
    if os.environ.get("GESTUREGEN_ADDON_ZIP"):
        zip_path = pathlib.Path(os.environ["GESTUREGEN_ADDON_ZIP"])
        assert zip_path.is_file(), f"no {zip_path}: the ctest fixture addon.package makes it"
        return zip_path
    zip_path = pathlib.Path(folder) / "gesturegen_blender.zip"
    subprocess.run(["bash", str(SOURCE_DIR / "scripts" / "package_addon.sh"), str(BUILD_DIR), str(zip_path)],
                   check=True)
    return zip_path


ADDON_PACKAGE = "gesturegen_blender"  # the add-on's package; its module name once enabled is ADDON_MODULE
ADDON_MODULE = None


def installs_as_extension():
    """Blender 4.2+ installs zips with a blender_manifest.toml as extensions (bl_pkg's operator)."""
    return hasattr(bpy.ops, "extensions") and "package_install_files" in dir(bpy.ops.extensions)


def install_addon(folder):
    """Installs the packaged zip the way a user does, into private user folders (the real user's
    Blender config is untouched), and enables it: on Blender 4.2+ as an extension (Get Extensions
    > Install from Disk, repository user_default; the module is bl_ext.user_default.<id>), on 3.4
    through Preferences > Add-ons > Install. Returns the installed package's folder. The package is
    also importable as `gesturegen_blender` in either case, so the tests import it one way."""
    global ADDON_MODULE
    zip_path = package_addon(folder)
    if installs_as_extension():
        repo = next(r for r in bpy.context.preferences.extensions.repos if r.module == "user_default")
        assert pathlib.Path(repo.directory).resolve().is_relative_to(pathlib.Path(tempfile.gettempdir()).resolve()), \
            f"the harness did not isolate the user folders: {repo.directory}"
        result = bpy.ops.extensions.package_install_files(filepath=str(zip_path), repo="user_default",
                                                          enable_on_install=True)
        assert result == {"FINISHED"}, result
        ADDON_MODULE = f"bl_ext.user_default.{ADDON_PACKAGE}"
        installed_root = pathlib.Path(repo.directory)
    else:
        os.environ["BLENDER_USER_SCRIPTS"] = str(pathlib.Path(folder) / "user_scripts")
        assert bpy.ops.preferences.addon_install(filepath=str(zip_path)) == {"FINISHED"}
        assert bpy.ops.preferences.addon_enable(module=ADDON_PACKAGE) == {"FINISHED"}
        ADDON_MODULE = ADDON_PACKAGE
        installed_root = pathlib.Path(folder)
    assert ADDON_MODULE in bpy.context.preferences.addons, sorted(bpy.context.preferences.addons.keys())
    print(f"install_addon: Blender {bpy.app.version_string} installed the zip as "
          + ("an extension (blender_manifest.toml)" if installs_as_extension()
             else "an add-on (bl_info): this Blender has no extensions"))
    package = importlib.import_module(ADDON_MODULE)
    sys.modules.setdefault(ADDON_PACKAGE, package)  # `from gesturegen_blender import native` in tests
    installed = pathlib.Path(package.__file__).resolve().parent
    assert installed.is_relative_to(installed_root.resolve()), (installed, installed_root)
    return installed


def _humanoid(names, arm_angle_deg=0.0, rolls=None):
    """Bone list (name, parent, head, tail) of a humanoid in Blender space (Z up, faces −Y, left
    = +X); `names` maps roles to bone names (None: no such bone). Arms hang arm_angle_deg below
    horizontal (0 = T-pose) with a slight forward bend at the elbow."""
    drop = math.radians(arm_angle_deg)
    bones = []

    def add(role, parent_role, head, tail):
        name = names.get(role)
        if name:
            bones.append((name, names.get(parent_role) if parent_role else None, head, tail,
                          (rolls or {}).get(role, 0.0)))

    add("hips", None, (0, 0, 1.0), (0, 0, 1.1))
    add("spine", "hips", (0, 0, 1.1), (0, 0, 1.22))
    add("spine1", "spine", (0, 0, 1.22), (0, 0.01, 1.34))
    add("spine2", "spine1", (0, 0.01, 1.34), (0, 0.01, 1.5))
    add("neck", "spine2", (0, 0.01, 1.5), (0, 0, 1.6))
    add("neck1", "neck", (0, 0, 1.6), (0, 0, 1.65))
    add("head", "neck1" if names.get("neck1") else "neck", (0, 0, 1.65), (0, 0, 1.85))
    for side, sx in (("l", 1.0), ("r", -1.0)):
        shoulder = (sx * 0.16, 0.0, 1.46)
        d = (math.cos(drop), -math.sin(drop))  # (out, down)
        elbow = (sx * (0.16 + 0.28 * d[0]), -0.02, 1.46 + 0.28 * d[1])
        wrist = (sx * (0.16 + 0.54 * d[0]), 0.0, 1.46 + 0.54 * d[1])
        hand = (sx * (0.16 + 0.64 * d[0]), 0.0, 1.46 + 0.64 * d[1])
        mid_upper = tuple((a + b) / 2 for a, b in zip(shoulder, elbow))
        mid_fore = tuple((a + b) / 2 for a, b in zip(elbow, wrist))
        add(f"{side}_clavicle", "spine2", (sx * 0.02, 0.0, 1.45), shoulder)
        if names.get(f"{side}_upper_twist"):
            add(f"{side}_upper", f"{side}_clavicle", shoulder, mid_upper)
            add(f"{side}_upper_twist", f"{side}_upper", mid_upper, elbow)
            add(f"{side}_fore", f"{side}_upper_twist", elbow, mid_fore)
            add(f"{side}_fore_twist", f"{side}_fore", mid_fore, wrist)
            add(f"{side}_hand", f"{side}_fore_twist", wrist, hand)
        else:
            add(f"{side}_upper", f"{side}_clavicle", shoulder, elbow)
            add(f"{side}_fore", f"{side}_upper", elbow, wrist)
            add(f"{side}_hand", f"{side}_fore", wrist, hand)
        add(f"{side}_thigh", "hips", (sx * 0.1, 0, 1.0), (sx * 0.1, 0, 0.55))
    return bones


def mixamo_bones(prefix="mixamorig:"):
    roles = {"hips": "Hips", "spine": "Spine", "spine1": "Spine1", "spine2": "Spine2", "neck": "Neck",
             "head": "Head"}
    for side, word in (("l", "Left"), ("r", "Right")):
        roles.update({f"{side}_clavicle": f"{word}Shoulder", f"{side}_upper": f"{word}Arm",
                      f"{side}_fore": f"{word}ForeArm", f"{side}_hand": f"{word}Hand",
                      f"{side}_thigh": f"{word}UpLeg"})
    return _humanoid({k: prefix + v for k, v in roles.items()})


def rigify_bones():
    """Rigify's deform-bone names: DEF-spine … DEF-spine.006, twist segments (.001) on the arms,
    A-pose arms, arbitrary rolls."""
    roles = {"hips": "DEF-spine", "spine": "DEF-spine.001", "spine1": "DEF-spine.002",
             "spine2": "DEF-spine.003", "neck": "DEF-spine.004", "neck1": "DEF-spine.005",
             "head": "DEF-spine.006"}
    for side, s in (("l", "L"), ("r", "R")):
        roles.update({f"{side}_clavicle": f"DEF-shoulder.{s}", f"{side}_upper": f"DEF-upper_arm.{s}",
                      f"{side}_upper_twist": f"DEF-upper_arm.{s}.001", f"{side}_fore": f"DEF-forearm.{s}",
                      f"{side}_fore_twist": f"DEF-forearm.{s}.001", f"{side}_hand": f"DEF-hand.{s}",
                      f"{side}_thigh": f"DEF-thigh.{s}"})
    rolls = {"l_upper": 0.7, "r_upper": -1.1, "l_fore": 2.0, "spine1": 0.4, "neck": -0.3}
    return _humanoid(roles, arm_angle_deg=40.0, rolls=rolls)


def build_armature(name, bones, location=(0, 0, 0)):
    """An armature object from (name, parent, head, tail, roll) tuples, linked and made active."""
    data = bpy.data.armatures.new(name)
    obj = bpy.data.objects.new(name, data)
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    view_layer = bpy.context.view_layer
    for other in view_layer.objects:
        if other is not None:
            other.select_set(False)
    view_layer.objects.active = obj
    obj.select_set(True)
    bpy.ops.object.mode_set(mode="EDIT")
    for bone_name, _parent, head, tail, roll in bones:
        edit = data.edit_bones.new(bone_name)
        edit.head, edit.tail, edit.roll = head, tail, roll
    for bone_name, parent, *_ in bones:
        if parent:
            data.edit_bones[bone_name].parent = data.edit_bones[parent]
    bpy.ops.object.mode_set(mode="OBJECT")
    return obj


def skin_mesh(armature):
    """A small mesh deformed by the armature (a triangle at each bone's head, weighted to it),
    so Blender's glTF exporter writes a skin."""
    verts, faces, groups = [], [], []
    for bone in armature.data.bones:
        h = bone.head_local
        base = len(verts)
        verts += [(h.x, h.y, h.z), (h.x + 0.02, h.y, h.z), (h.x, h.y + 0.02, h.z)]
        faces.append((base, base + 1, base + 2))
        groups.append((bone.name, [base, base + 1, base + 2]))
    mesh = bpy.data.meshes.new(armature.name + "_mesh")
    mesh.from_pydata(verts, [], faces)
    obj = bpy.data.objects.new(armature.name + "_mesh", mesh)
    bpy.context.scene.collection.objects.link(obj)
    obj.parent = armature
    for bone_name, indices in groups:
        obj.vertex_groups.new(name=bone_name).add(indices, 1.0, "REPLACE")
    obj.modifiers.new("Armature", "ARMATURE").object = armature
    return obj


def rest_body_axes(armature, bonemap):
    """B_rig: columns left, up, forward of the armature's rest pose, armature space."""
    head = {j: np.array(armature.data.bones[b].head_local) for j, b in bonemap.items() if b}
    up = head["neck"] - head["spine"]
    up /= np.linalg.norm(up)
    left = head["l_shoulder"] - head["r_shoulder"]
    left -= up * left.dot(up)
    left /= np.linalg.norm(left)
    return np.column_stack([left, up, np.cross(left, up)])


def expected_vectors(dir_vecs, armature, bonemap):
    """The clip's (frames, 9, 3) dataset-frame vectors expressed in the armature's space."""
    to_rig = rest_body_axes(armature, bonemap) @ DATASET_BODY.T
    return np.einsum("ij,fbj->fbi", to_rig, dir_vecs.astype(np.float64))


def posed_vectors(armature, bonemap, scene_frame):
    """Blender's own FK: the exact bones' world (armature-space) directions at a scene frame."""
    bpy.context.scene.frame_set(scene_frame)
    pose = armature.pose.bones
    result = {}
    for b, (parent, child) in EXACT_BONES.items():
        v = np.array(pose[bonemap[child]].head) - np.array(pose[bonemap[parent]].head)
        result[b] = v / np.linalg.norm(v)
    return result


def angle_deg(a, b):
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    c = a.dot(b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def run(*cases):
    suite = unittest.TestSuite()
    for case in cases:
        suite.addTests(unittest.defaultTestLoader.loadTestsFromTestCase(case))
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    if not result.wasSuccessful():
        raise SystemExit(1)


class HelperChecks(unittest.TestCase):
    """The test armatures are humanoids in the stated orientation (Z up, facing −Y, left +X)."""

    def test_mixamo_armature_axes(self):
        arm = build_armature("check_mixamo", mixamo_bones())
        bonemap = {"spine": "mixamorig:Spine", "neck": "mixamorig:Neck", "l_shoulder": "mixamorig:LeftArm",
                   "r_shoulder": "mixamorig:RightArm"}
        axes = rest_body_axes(arm, bonemap)
        np.testing.assert_allclose(axes[:, 1], (0, 0, 1), atol=0.1)   # up +Z
        np.testing.assert_allclose(axes[:, 0], (1, 0, 0), atol=1e-6)  # left +X
        np.testing.assert_allclose(axes[:, 2], (0, -1, 0), atol=0.1)  # faces −Y

    def test_dataset_body_maps_mean_pose_up_and_forward(self):
        # The mean spine vector points up (−y) and the wrists lie forward (+z) in the dataset frame.
        self.assertGreater(DATASET_BODY[:, 1].dot(MEAN_DIR_VEC[0]), 0.95)
        self.assertGreater(DATASET_BODY[:, 2].dot(MEAN_DIR_VEC[5]), 0.7)
        self.assertAlmostEqual(np.linalg.det(DATASET_BODY), 1.0)

    def test_rigify_bones_have_twist_segments(self):
        arm = build_armature("check_rigify", rigify_bones())
        fore = arm.data.bones["DEF-forearm.L"]
        self.assertEqual(fore.parent.name, "DEF-upper_arm.L.001")
        np.testing.assert_allclose(np.array(fore.head_local), np.array(fore.parent.tail_local), atol=1e-6)


if __name__ == "__main__":
    run(HelperChecks)
