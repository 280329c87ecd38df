"""The data subcommands as a user runs them: corpus synth → dataset build → dataset info,
import-bvh on a BVH written here, and the errors users see (exit 2, file named)."""
import json
import os
import subprocess
import tempfile
import unittest

CLI = os.environ.get("GESTUREGEN_CLI", "build/bin/gesturegen")
SHARED = os.environ.get("GESTUREGEN_SHARED_DATA", "")


def load_json(path):
    with open(path) as f:
        return json.load(f)


def write_json(path, value):
    with open(path, "w") as f:
        json.dump(value, f)


def run(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=600)


BVH = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Neck
    {
      OFFSET 0 40 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT Head
      {
        OFFSET 0 10 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 15 0
        }
      }
      JOINT LeftArm
      {
        OFFSET 18 -5 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT LeftForeArm
        {
          OFFSET 30 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT LeftHand
          {
            OFFSET 28 0 0
            CHANNELS 3 Zrotation Xrotation Yrotation
            End Site
            {
              OFFSET 8 0 0
            }
          }
        }
      }
      JOINT RightArm
      {
        OFFSET -18 -5 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT RightForeArm
        {
          OFFSET -30 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT RightHand
          {
            OFFSET -28 0 0
            CHANNELS 3 Zrotation Xrotation Yrotation
            End Site
            {
              OFFSET -8 0 0
            }
          }
        }
      }
    }
  }
}
MOTION
Frames: 31
Frame Time: 0.0333333333333
"""


def bvh_frame(i):
    # Left arm lowered to hang at the side (Zrotation −90 turns +x towards −y), the rest in T.
    values = [0, 100, 0, 0, 0, 0] + [0] * 27
    values[6 + 3 * 3] = -90 + i  # LeftArm Zrotation (joint 4, ZXY)
    return " ".join(str(v) for v in values)


BONEMAP = {"format": "gesturegen-bonemap", "version": 1,
           "joints": {"spine": "Spine", "neck": "Neck", "nose": None, "head": "Head",
                      "l_shoulder": "LeftArm", "l_elbow": "LeftForeArm", "l_wrist": "LeftHand",
                      "r_shoulder": "RightArm", "r_elbow": "RightForeArm", "r_wrist": "RightHand"}}


class DataCli(unittest.TestCase):
    def test_corpus_then_dataset_then_info(self):
        with tempfile.TemporaryDirectory() as tmp:
            corpus = os.path.join(tmp, "corpus")
            r = run("corpus", "synth", "--out", corpus, "--clips", "5", "--seed", "4", "--speakers", "2")
            self.assertEqual(r.returncode, 0, r.stderr)
            names = sorted(os.listdir(corpus))
            self.assertIn("corpus.json", names)
            for i in range(5):
                for ext in (".wav", ".json", ".clip.json"):
                    self.assertIn("synth_%05d%s" % (i, ext), names)
            clip = load_json(os.path.join(corpus, "synth_00000.clip.json"))
            self.assertEqual(clip["fps"], 15)
            self.assertEqual(clip["frame"], "dataset")
            ds = os.path.join(tmp, "ds")
            r = run("dataset", "build", "--source", corpus, "--out", ds, "--val", "0.2", "--test", "0.2")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("dataset:", r.stderr)  # progress
            manifest = load_json(os.path.join(ds, "manifest.json"))
            self.assertEqual(manifest["format"], "gesturegen-dataset")
            self.assertEqual(manifest["source"]["format"], "synth")
            total = sum(manifest["splits"][s]["segments"] for s in ("train", "val", "test"))
            self.assertEqual(total, manifest["segments"])
            expected_cut = sum((c["frames"] - 34) // 10 + 1 for c in manifest["clips"] if c["frames"] >= 34)
            self.assertEqual(manifest["filters"]["segments"], expected_cut)
            self.assertEqual(os.path.getsize(os.path.join(ds, "poses.f32")), manifest["segments"] * 34 * 27 * 4)
            r = run("dataset", "info", ds)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("speakers  2", r.stdout)
            self.assertIn("train", r.stdout)

    def test_import_bvh_with_bone_map_and_errors(self):
        with tempfile.TemporaryDirectory() as tmp:
            bvh = os.path.join(tmp, "arm.bvh")
            with open(bvh, "w") as f:
                f.write(BVH + "\n".join(bvh_frame(i) for i in range(31)) + "\n")
            bonemap = os.path.join(tmp, "map.json")
            write_json(bonemap, BONEMAP)
            out = os.path.join(tmp, "arm.clip.json")
            r = run("import-bvh", bvh, "--out", out, "--bonemap", bonemap)
            self.assertEqual(r.returncode, 0, r.stderr)
            clip = load_json(out)
            self.assertEqual(len(clip["dir_vecs"]), 16)  # 1 s at 30 fps → 0 … 1 s at 15 fps
            first = clip["dir_vecs"][0]
            # Left upper arm hanging down: +y in the dataset frame (up is −y).
            self.assertGreater(first[4][1], 0.99)
            # Right arm in a T: straight out to the character's right, +x.
            self.assertGreater(first[7][0], 0.99)
            self.assertLess(first[0][1], -0.99)  # spine up
            # Truncated file: exit 2 and the file named.
            cut = os.path.join(tmp, "cut.bvh")
            with open(cut, "w") as f:
                f.write(BVH + bvh_frame(0) + "\n")
            r = run("import-bvh", cut, "--out", os.path.join(tmp, "x.clip.json"), "--bonemap", bonemap)
            self.assertEqual(r.returncode, 2)
            self.assertIn("cut.bvh", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(tmp, "x.clip.json")))

    def test_dataset_build_rejects_a_wav_without_transcript(self):
        with tempfile.TemporaryDirectory() as tmp:
            corpus = os.path.join(tmp, "corpus")
            self.assertEqual(run("corpus", "synth", "--out", corpus, "--clips", "1").returncode, 0)
            os.remove(os.path.join(corpus, "synth_00000.json"))
            r = run("dataset", "build", "--source", corpus, "--out", os.path.join(tmp, "ds"))
            self.assertEqual(r.returncode, 2)
            self.assertIn("synth_00000.wav", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(tmp, "ds")))

    @unittest.skipUnless(SHARED and os.path.isdir(os.path.join(SHARED, "bvh")), "no shared data")
    def test_import_real_bandai_bvh(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "guide.clip.json")
            r = run("import-bvh", os.path.join(SHARED, "bvh", "bandai1_guide_normal_001.bvh"), "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            clip = load_json(out)
            self.assertEqual(len(clip["dir_vecs"]), 43)
            self.assertTrue(all(f[0][1] < -0.5 for f in clip["dir_vecs"]))


if __name__ == "__main__":
    unittest.main()
