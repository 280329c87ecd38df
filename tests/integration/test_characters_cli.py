"""Characters through the CLI, as a user runs them:
- VRM: samples built here from our default character (`gesturegen rig make-default`) with every
  node renamed so no name says what it is, plus a VRM 1.0 (VRMC_vrm) or 0.x (VRM) humanoid table;
  `retarget --bonemap auto` must map them from the table, and the Khronos validator must report
  no issue on the output that the input did not already have.
- one export path: --fps is honoured by retarget, export-bvh and export-texture alike.
- hands out of the body on the demo clip (`gesturegen generate` on assets/demo/sentence.txt, the
  demo's own sentence): `rig hands` measures, on the skinned mesh itself, how often a hand is
  inside the torso with and without the rule — under 1 % with it — and that the arms are left
  exactly as the clip says on every frame the rule does not touch (within 3°), on the default
  character and, when the shared samples are present, on CesiumMan. Skipped when the CLI has no
  generator (built without libtorch: exit code 3)."""
import collections
import json
import os
import struct
import subprocess
import tempfile
import unittest

from gesturegen_testing import CLI, SHARED_DATA, SOURCE_DIR, run_cli, scratch, wobbling_dir_vecs, write_clip_json

VALIDATE = SOURCE_DIR / "tests" / "tools" / "validate_gltf.mjs"
CESIUM_MAP = {"spine": "#11", "neck": "#19", "nose": None, "head": "#20", "l_shoulder": "#16", "l_elbow": "#17",
              "l_wrist": "#18", "r_shoulder": "#13", "r_elbow": "#14", "r_wrist": "#15"}


def validate(path):
    result = subprocess.run(["node", str(VALIDATE), str(path)], capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"validator could not run (scripts/setup.sh installs it): {result.stderr}")
    return json.loads(result.stdout)


def issues(report):
    return collections.Counter((m["code"], m["pointer"]) for m in report["messages"])


def read_glb(path):
    data = path.read_bytes()
    json_length = struct.unpack_from("<I", data, 12)[0]
    document = json.loads(data[20:20 + json_length])
    return document, data[20 + json_length:]


def write_glb(path, document, bin_chunk):
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + bin_chunk
    path.write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


VRM_BONES = {"hips": "hips", "spine": "spine_01", "chest": "spine_02", "upperChest": "spine_03", "neck": "neck",
             "head": "head", "leftShoulder": "clavicle.L", "leftUpperArm": "upper_arm.L", "leftLowerArm": "forearm.L",
             "leftHand": "hand.L", "rightShoulder": "clavicle.R", "rightUpperArm": "upper_arm.R",
             "rightLowerArm": "forearm.R", "rightHand": "hand.R", "leftUpperLeg": "thigh.L", "leftLowerLeg": "shin.L",
             "leftFoot": "foot.L", "rightUpperLeg": "thigh.R", "rightLowerLeg": "shin.R", "rightFoot": "foot.R"}


def vrm_sample(default_glb, out, version):
    """The default character as a VRM avatar: opaque node names, the humanoid table by node."""
    document, bin_chunk = read_glb(default_glb)
    node_of = {node.get("name"): i for i, node in enumerate(document["nodes"])}
    for i, node in enumerate(document["nodes"]):
        node["name"] = f"node_{i:02d}"
    if version == 1:
        table = {vrm: {"node": node_of[ours]} for vrm, ours in VRM_BONES.items()}
        document["extensionsUsed"] = ["VRMC_vrm"]
        document["extensions"] = {"VRMC_vrm": {"specVersion": "1.0", "meta": {"name": "sample"},
                                               "humanoid": {"humanBones": table}}}
    else:
        table = [{"bone": vrm, "node": node_of[ours], "useDefaultValues": True} for vrm, ours in VRM_BONES.items()]
        document["extensionsUsed"] = ["VRM"]
        document["extensions"] = {"VRM": {"specVersion": "0.0", "humanoid": {"humanBones": table}}}
    write_glb(out, document, bin_chunk)
    return out


class Vrm(unittest.TestCase):
    def test_vrm_1_and_0_map_from_their_humanoid_table_and_stay_valid(self):
        folder = scratch(self)
        run_cli("rig", "make-default", "--out", folder / "default.glb")
        clip = write_clip_json(folder / "talk.clip.json", wobbling_dir_vecs(30, seed=4))
        for version in (1, 0):
            sample = vrm_sample(folder / "default.glb", folder / f"avatar{version}.vrm", version)
            inspect = run_cli("rig", "inspect", sample)
            self.assertIn('"l_shoulder": "node_', inspect.stdout)
            before = validate(sample)
            for name in (f"out{version}.vrm", f"out{version}.gltf"):
                out = folder / name
                run_cli("retarget", "--clip", clip, "--rig", sample, "--out", out)
                after = validate(out)
                new = issues(after) - issues(before)
                self.assertEqual(dict(new), {}, f"{name}: new validator issues")
                self.assertEqual(after["errors"], 0, after["messages"][:3])
            # Without the table the names say nothing: detection refuses.
            document, bin_chunk = read_glb(sample)
            del document["extensions"]
            write_glb(folder / "plain.glb", document, bin_chunk)
            refused = run_cli("retarget", "--clip", clip, "--rig", folder / "plain.glb", "--out", folder / "x.glb",
                              check=False)
            self.assertEqual(refused.returncode, 2)
            self.assertIn("could not find the rig joints", refused.stderr)


class OneExportPath(unittest.TestCase):
    def test_every_exporter_honours_fps(self):
        folder = scratch(self)
        clip = write_clip_json(folder / "c.clip.json", wobbling_dir_vecs(31, seed=2))  # 2 s at 15 fps
        run_cli("export-bvh", "--clip", clip, "--out", folder / "c.bvh", "--fps", "30")
        frames = next(line for line in (folder / "c.bvh").read_text().splitlines() if line.startswith("Frames:"))
        self.assertEqual(frames, "Frames: 61")
        self.assertIn("Frame Time: 0.0333", (folder / "c.bvh").read_text())
        texture = run_cli("export-texture", "--clip", clip, "--rig", "default", "--out", folder / "c.exr",
                          "--fps", "30")
        self.assertIn("× 61 frames at 30 fps", texture.stdout)
        gltf = run_cli("retarget", "--clip", clip, "--rig", "default", "--out", folder / "c.glb", "--fps", "30")
        self.assertIn("61 keyframes at 30 fps", gltf.stdout)
        bad = run_cli("export-bvh", "--clip", clip, "--out", folder / "d.bvh", "--fps", "0", check=False)
        self.assertEqual(bad.returncode, 2)
        self.assertIn("--fps", bad.stderr)


class HandsOnTheDemoClip(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not CLI.exists():
            raise unittest.SkipTest("the CLI is not built")
        cls._tmp = tempfile.TemporaryDirectory(prefix="gesturegen-hands-")
        cls.clip = os.path.join(cls._tmp.name, "demo.clip.json")
        sentence = (SOURCE_DIR / "assets" / "demo" / "sentence.txt").read_text().strip()
        result = run_cli("generate", "--text", sentence, "--out", cls.clip, check=False)
        if result.returncode == 3:
            raise unittest.SkipTest("this gesturegen was built without libtorch (no generator)")
        if result.returncode != 0:
            raise AssertionError(result.stderr)

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    def check(self, rig, *extra):
        report = json.loads(run_cli("rig", "hands", "--clip", self.clip, "--rig", rig, "--json", *extra).stdout)
        print(f"HANDS {rig}: {json.dumps(report)}")
        self.assertTrue(report["torso_from_mesh"] and report["measured_on_mesh"])
        self.assertLess(report["hand_inside_after"], 0.01 * report["frames"])
        self.assertLess(report["forearm_inside_after"], 0.02 * report["frames"])
        self.assertLess(report["largest_change_elsewhere_deg"], 3.0)
        self.assertLessEqual(report["jitter_after"], 1.05 * report["jitter_before"])
        return report

    def test_default_character(self):
        self.check("default")

    @unittest.skipUnless(SHARED_DATA and (SHARED_DATA / "rigs" / "cesium_man.gltf").exists(), "shared samples absent")
    def test_cesium_man(self):
        bonemap = os.path.join(self._tmp.name, "cesium.bonemap.json")
        with open(bonemap, "w") as f:
            json.dump({"format": "gesturegen-bonemap", "version": 1, "joints": CESIUM_MAP}, f)
        report = self.check(str(SHARED_DATA / "rigs" / "cesium_man.gltf"), "--bonemap", bonemap)
        self.assertGreater(report["forearm_inside_before"], 0.1 * report["frames"])  # the rule has work here


if __name__ == "__main__":
    unittest.main()
