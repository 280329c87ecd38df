"""gesturegen retarget, end to end: a test clip onto our default rig (the Khronos validator must
report 0 errors and 0 warnings) and onto CesiumMan when the shared samples are present (the
output must add no validator issue the input did not already have)."""
import collections
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

CLI = os.environ.get("GESTUREGEN_CLI", "")
SOURCE = os.environ.get("GESTUREGEN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SHARED = os.environ.get("GESTUREGEN_SHARED_DATA", os.path.join(SOURCE, "..", "shared", "data"))
DEFAULT_RIG = os.path.join(SOURCE, "assets", "rigs", "default.glb")
CESIUM = os.path.join(SHARED, "rigs", "cesium_man.gltf")
VALIDATE = os.path.join(SOURCE, "tests", "tools", "validate_gltf.mjs")
MAKE_CLIP = os.path.join(SOURCE, "tests", "tools", "make_test_clip.py")


def run(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


def validate(path):
    result = subprocess.run(["node", VALIDATE, path], capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"validator could not run (scripts/setup.sh installs it): {result.stderr}")
    return json.loads(result.stdout)


def load_gltf_json(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] == b"glTF":
        length, kind = struct.unpack_from("<II", data, 12)
        assert kind == 0x4E4F534A
        return json.loads(data[20:20 + length])
    return json.loads(data)


def accessor_floats(path, document, index):
    """Reads a FLOAT accessor of a .glb (BIN chunk) or a .gltf with data: URIs."""
    import base64
    accessor = document["accessors"][index]
    view = document["bufferViews"][accessor["bufferView"]]
    buffer = document["buffers"][view["buffer"]]
    if "uri" in buffer:
        blob = base64.b64decode(buffer["uri"].split(",", 1)[1])
    else:
        with open(path, "rb") as f:
            data = f.read()
        json_length = struct.unpack_from("<I", data, 12)[0]
        at = 20 + json_length
        bin_length = struct.unpack_from("<I", data, at)[0]
        blob = data[at + 8:at + 8 + bin_length]
    components = {"SCALAR": 1, "VEC4": 4}[accessor["type"]]
    offset = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    return struct.unpack_from("<%df" % (accessor["count"] * components), blob, offset)


class RetargetCliTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not CLI or not os.path.exists(CLI):
            raise unittest.SkipTest("GESTUREGEN_CLI is not set")
        cls.tmp = tempfile.mkdtemp(prefix="gesturegen-retarget-")
        cls.clip = os.path.join(cls.tmp, "wave.clip.json")
        subprocess.run([sys.executable, MAKE_CLIP, cls.clip, "--frames", "45"], check=True)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_default_rig_is_valid_with_zero_errors_and_warnings(self):
        for name in ("out.glb", "out.gltf"):
            out = os.path.join(self.tmp, name)
            result = run("retarget", "--clip", self.clip, "--rig", DEFAULT_RIG, "--out", out)
            self.assertEqual(result.returncode, 0, result.stderr)
            report = validate(out)
            self.assertEqual((report["errors"], report["warnings"]), (0, 0), report["messages"][:5])
            document = load_gltf_json(out)
            animation = document["animations"][-1]
            self.assertEqual(animation["name"], "wave")
            self.assertTrue(all(s["interpolation"] == "LINEAR" for s in animation["samplers"]))
            self.assertTrue(all(c["target"]["path"] == "rotation" for c in animation["channels"]))
            times = accessor_floats(out, document, animation["samplers"][0]["input"])
            self.assertEqual(len(times), 45)
            for k, t in enumerate(times):
                self.assertAlmostEqual(t, k / 15, places=5)
            # The rig's own content is all still there.
            rig = load_gltf_json(DEFAULT_RIG)
            for key in ("nodes", "meshes", "skins", "materials"):
                self.assertEqual(len(document[key]), len(rig[key]), key)
            self.assertEqual(document["meshes"], rig["meshes"])

    def test_fps_and_name_options(self):
        out = os.path.join(self.tmp, "fps.glb")
        result = run("retarget", "--clip", self.clip, "--rig", DEFAULT_RIG, "--out", out, "--fps", "30",
                     "--name", "Talk")
        self.assertEqual(result.returncode, 0, result.stderr)
        document = load_gltf_json(out)
        animation = document["animations"][-1]
        self.assertEqual(animation["name"], "Talk")
        times = accessor_floats(out, document, animation["samplers"][0]["input"])
        self.assertEqual(len(times), 89)  # 44 intervals of 1/15 s at 30 fps, both ends
        self.assertAlmostEqual(times[-1], 44 / 15, places=5)
        self.assertEqual(validate(out)["errors"], 0)

    def test_bad_input_exits_2_and_names_the_problem(self):
        out = os.path.join(self.tmp, "bad.glb")
        result = run("retarget", "--clip", os.path.join(self.tmp, "missing.clip.json"), "--rig", DEFAULT_RIG,
                     "--out", out)
        self.assertEqual(result.returncode, 2)
        self.assertIn("missing.clip.json", result.stderr)
        result = run("retarget", "--clip", self.clip, "--rig", DEFAULT_RIG, "--out", out, "--bonemap", "unreal")
        self.assertEqual(result.returncode, 2)
        self.assertIn("joints.", result.stderr)
        self.assertFalse(os.path.exists(out))

    @unittest.skipUnless(os.path.exists(CESIUM), "shared sample rigs absent")
    def test_cesium_man_by_node_index_adds_no_validator_issue(self):
        document = load_gltf_json(CESIUM)
        self.assertTrue(all("name" not in n for n in document["nodes"]), "CesiumMan's nodes are unnamed here")
        bone_map = {"format": "gesturegen-bonemap", "version": 1, "joints": {
            "spine": "#11", "neck": "#19", "nose": None, "head": "#20",
            "l_shoulder": "#16", "l_elbow": "#17", "l_wrist": "#18",
            "r_shoulder": "#13", "r_elbow": "#14", "r_wrist": "#15"}}
        map_path = os.path.join(self.tmp, "cesium.bonemap.json")
        with open(map_path, "w") as f:
            json.dump(bone_map, f)
        before = validate(CESIUM)
        for name in ("cesium.gltf", "cesium.glb"):
            out = os.path.join(self.tmp, name)
            result = run("retarget", "--clip", self.clip, "--rig", CESIUM, "--bonemap", map_path, "--out", out)
            self.assertEqual(result.returncode, 0, result.stderr)
            after = validate(out)
            issues = lambda r: collections.Counter((m["code"], m["pointer"]) for m in r["messages"])
            new = issues(after) - issues(before)
            self.assertEqual(dict(new), {}, f"{name}: new validator issues")
            self.assertEqual((after["errors"], after["warnings"]), (before["errors"], before["warnings"]))
            out_document = load_gltf_json(out)
            self.assertEqual(len(out_document["animations"]), len(document["animations"]) + 1)
            self.assertEqual(out_document["animations"][0], document["animations"][0])


if __name__ == "__main__":
    unittest.main()
