"""`gesturegen motion` on clips and a BVH whose figures are known from how they are built, its
report, strip and plot files, the errors users see (exit 2, the file named), and that it never
opens libtorch. With ../shared/data, also the real BEAT2 speech through generate (skipped without)."""
import json
import struct
import unittest

import numpy as np

from gesturegen_testing import (MEAN_DIR_VEC, SHARED_DATA, run_cli, scratch, wobbling_dir_vecs,
                                write_clip_json)
from test_data_cli import BONEMAP, BVH, bvh_frame
from test_generate_cli import has_generator
from test_torch_free_start import opened_libraries, torch_libraries

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
except ImportError:  # python3-matplotlib is in scripts/setup.sh
    mpimg = None


def turning_left_upper_arm(frames, degrees_per_frame):
    """The mean pose with the left upper arm swinging out sideways from straight down (+y in the
    dataset frame) by a fixed angle per frame, starting at 10°."""
    vecs = np.repeat(MEAN_DIR_VEC[None] / np.linalg.norm(MEAN_DIR_VEC, axis=1)[None, :, None], frames, axis=0)
    angle = np.radians(10.0 + degrees_per_frame * np.arange(frames))
    vecs[:, 4] = np.stack([-np.sin(angle), np.cos(angle), np.zeros(frames)], axis=1)
    return vecs


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    return struct.unpack(">II", data[16:24])


class MotionCli(unittest.TestCase):
    def setUp(self):
        self.dir = scratch(self)

    def motion(self, *args):
        return json.loads(run_cli("motion", *args, "--json").stdout)

    def test_an_upper_arm_turning_3_degrees_a_frame_moves_at_45_degrees_per_second(self):
        clip = write_clip_json(self.dir / "turn.clip.json", turning_left_upper_arm(40, 3.0))
        report = self.motion(clip)["generated"]
        # One bone of four at 3° × 15 fps = 45 °/s: the left arm (2 bones) 22.5, all four 11.25.
        self.assertAlmostEqual(report["left_arm_speed_deg_s"], 22.5, places=3)
        self.assertAlmostEqual(report["right_arm_speed_deg_s"], 0.0, places=3)
        self.assertAlmostEqual(report["arm_speed_deg_s"], 11.25, places=3)
        self.assertIsNone(report["speed_balance"])
        # Left raise 10°, 13°, … 127°; the right upper arm of the mean pose stays where it is.
        left = 10.0 + 3.0 * np.arange(40)
        right_vec = MEAN_DIR_VEC[7] / np.linalg.norm(MEAN_DIR_VEC[7])
        right = np.degrees(np.arccos(right_vec[1]))  # against down = +y
        raises = np.concatenate([left, np.full(40, right)])
        self.assertAlmostEqual(report["raise_mean_deg"], raises.mean(), places=3)
        self.assertAlmostEqual(report["raise_sd_deg"], raises.std(), places=3)
        self.assertAlmostEqual(report["raised_above_60_share"], np.mean((left > 60) | (right > 60)), places=9)
        self.assertEqual(report["frames"], 40)

    def test_a_gltf_twin_gives_the_same_figures_and_distance_zero(self):
        vecs = wobbling_dir_vecs(90, seed=3, amplitude=0.4)
        dataset = write_clip_json(self.dir / "a.clip.json", vecs)
        gltf = write_clip_json(self.dir / "a_gltf.clip.json", vecs * np.array([-1.0, -1.0, 1.0]), frame="gltf")
        report = self.motion(dataset, "--reference", gltf)
        for key, value in report["generated"].items():
            self.assertAlmostEqual(value, report["reference"][key], places=6, msg=key)
        self.assertAlmostEqual(report["pose_frechet_distance"], 0.0, places=6)
        self.assertAlmostEqual(report["ratios"]["arm_speed_deg_s"], 1.0, places=9)

    def test_a_bvh_reference_is_imported_at_15_fps(self):
        # test_data_cli's BVH: at 30 fps the left arm rises 1° a frame from hanging straight down
        # (0°) to 30°, the forearm turning with it; the right arm is held out in a T (90°). At
        # 15 fps: 16 frames, both left bones turn 2° a frame = 30 °/s, the right arm is still.
        bvh = self.dir / "arm.bvh"
        bvh.write_text(BVH + "\n".join(bvh_frame(i) for i in range(31)) + "\n")
        bonemap = self.dir / "map.json"
        bonemap.write_text(json.dumps(BONEMAP))
        clip = write_clip_json(self.dir / "g.clip.json", wobbling_dir_vecs(50, seed=1))
        reference = self.motion(clip, "--reference", bvh, "--bonemap", bonemap)["reference"]
        self.assertEqual(reference["frames"], 16)
        self.assertAlmostEqual(reference["left_arm_speed_deg_s"], 30.0, places=2)
        self.assertAlmostEqual(reference["right_arm_speed_deg_s"], 0.0, places=2)
        self.assertAlmostEqual(reference["arm_speed_deg_s"], 15.0, places=2)
        self.assertAlmostEqual(reference["raise_mean_deg"], (15.0 + 90.0) / 2, places=2)
        self.assertEqual(reference["raised_above_60_share"], 1.0)

    def test_report_strip_and_plot_files(self):
        g = write_clip_json(self.dir / "g.clip.json", wobbling_dir_vecs(60, seed=1, amplitude=0.2))
        r = write_clip_json(self.dir / "r.clip.json", wobbling_dir_vecs(150, seed=2, amplitude=0.5))
        out, strip, plot = self.dir / "report.json", self.dir / "strip.png", self.dir / "plot.png"
        printed = self.motion(g, "--reference", r, "--out", out, "--strip", strip, "--plot", plot)
        written = json.loads(out.read_text())
        self.assertEqual(written, printed)
        self.assertEqual(written["sources"], {"generated": str(g), "reference": str(r)})
        self.assertGreater(written["pose_frechet_distance"], 0.0)
        self.assertEqual(sorted(written), ["generated", "pose_frechet_distance", "ratios", "reference", "sources"])
        width, height = png_size(strip)
        self.assertGreater(width, height)  # poses left to right
        if mpimg is None:
            self.skipTest("python3-matplotlib is not installed: the plot's pixels are not read")
        pixels = np.rint(mpimg.imread(str(plot)) * 255).astype(int)
        self.assertTrue((pixels[..., 3] == 255).all(), "the plot is opaque")
        colors = {tuple(p) for p in pixels[..., :3].reshape(-1, 3)}
        self.assertIn((0x48, 0x78, 0xcf), colors)  # the clip's bars
        self.assertIn((0xe5, 0x98, 0x4a), colors)  # the reference's bars

    def test_alone_a_clip_has_no_reference_ratios_or_distance(self):
        g = write_clip_json(self.dir / "g.clip.json", wobbling_dir_vecs(30, seed=1))
        report = self.motion(g)
        self.assertEqual(sorted(report), ["generated", "sources"])
        self.assertIsNone(report["sources"]["reference"])
        table = run_cli("motion", g).stdout
        self.assertIn("arm speed", table)
        self.assertIn("jitter", table)

    def test_bad_input_is_refused_naming_the_file(self):
        good = write_clip_json(self.dir / "good.clip.json", wobbling_dir_vecs(30, seed=1))
        doc = json.loads(good.read_text())
        doc["skeleton"] = "smplx"
        smplx = self.dir / "smplx.clip.json"
        smplx.write_text(json.dumps(doc))
        armless = self.dir / "armless.bvh"
        # The test BVH with its arms cut off: Hips, Spine, Neck, Head.
        hierarchy = BVH.split("      JOINT LeftArm")[0] + "    }\n  }\n}\nMOTION\nFrames: 2\nFrame Time: 0.0333333\n"
        armless.write_text(hierarchy + "0 100 0 0 0 0 0 0 0 0 0 0 0 0 0\n" * 2)
        cases = {
            "wrong skeleton": ((smplx,), "smplx.clip.json: skeleton"),
            "missing file": ((self.dir / "nope.clip.json",), "nope.clip.json: no such file"),
            "missing reference": ((good, "--reference", self.dir / "gone.bvh"), "gone.bvh"),
            "bvh without arms": ((good, "--reference", armless), "armless.bvh"),
            "two frames": ((write_clip_json(self.dir / "two.clip.json", wobbling_dir_vecs(2, seed=1)),),
                           "two.clip.json: dir_vecs: has 2 frames"),
            "30 fps": ((write_clip_json(self.dir / "fast.clip.json", wobbling_dir_vecs(30, seed=1), fps=30),),
                       "fast.clip.json: fps: is 30"),
            "bone map without bvh": ((good, "--bonemap", self.dir / "map.json"), "--bonemap"),
            "plot not png": ((good, "--plot", self.dir / "plot.jpg"), "must end in .png"),
        }
        for name, (args, expected) in cases.items():
            with self.subTest(name):
                result = run_cli("motion", *args, "--out", self.dir / "report.json", check=False)
                self.assertEqual(result.returncode, 2, result.stderr)
                self.assertIn(expected, result.stderr)
                self.assertFalse((self.dir / "report.json").exists())

    def test_motion_never_opens_libtorch(self):
        clip = write_clip_json(self.dir / "a.clip.json", wobbling_dir_vecs(40, seed=1))
        opened, result = opened_libraries("motion", clip, "--reference", clip, "--plot", self.dir / "p.png")
        self.assertEqual(result.returncode, 0, result.stderr[-2000:])
        self.assertIn("libc.so.6", " ".join(opened))
        self.assertEqual(torch_libraries(opened), [])


class MotionPython(unittest.TestCase):
    def test_the_module_gives_the_cli_report(self):
        import gesturegen
        folder = scratch(self)
        g = write_clip_json(folder / "g.clip.json", wobbling_dir_vecs(60, seed=5))
        r = write_clip_json(folder / "r.clip.json", wobbling_dir_vecs(45, seed=6, amplitude=0.5))
        cli = json.loads(run_cli("motion", g, "--reference", r, "--json").stdout)
        del cli["sources"]
        python = gesturegen.motion_statistics(str(g), reference=gesturegen.read_clip(str(r)))
        self.assertEqual(sorted(python), sorted(cli))
        # The reference went through numpy as float32 and was normalised once more: equal to 1e-6.
        for side in ("generated", "reference", "ratios"):
            for key, value in cli[side].items():
                self.assertAlmostEqual(python[side][key], value, places=6, msg=f"{side}.{key}")
        self.assertEqual(sorted(gesturegen.motion_statistics(g)), ["generated"])
        with self.assertRaises(gesturegen.InputError):
            gesturegen.motion_statistics({"dir_vecs": wobbling_dir_vecs(2, seed=1)})


class MotionInEvaluate(unittest.TestCase):
    def test_the_long_form_report_has_the_motion_of_its_saved_clips(self):
        if not has_generator():
            self.skipTest("gesturegen was built without libtorch")
        folder = scratch(self)
        run_cli("corpus", "synth", "--out", folder / "corpus", "--clips", "2", "--seed", "3", "--speakers", "1")
        run_cli("evaluate", "--corpus", folder / "corpus", "--out", folder / "report.json",
                "--save-clips", folder / "clips", "--max-clips", "1")
        motion = json.loads((folder / "report.json").read_text())["motion"]
        # The saved clip is the generated one cut to the ground truth's length; the ground truth
        # is at most that long, so `motion` on the two files must give the report's numbers.
        saved = folder / "clips" / "synth_00000.generated.clip.json"
        truth = folder / "corpus" / "synth_00000.clip.json"
        if len(json.loads(truth.read_text())["dir_vecs"]) > len(json.loads(saved.read_text())["dir_vecs"]):
            self.skipTest("this clip's ground truth is longer than its generated motion")
        cli = json.loads(run_cli("motion", saved, "--reference", truth, "--json").stdout)
        for side in ("generated", "reference", "ratios"):
            for key, value in cli[side].items():
                self.assertAlmostEqual(motion[side][key], value, places=6, msg=f"{side}.{key}")
        self.assertAlmostEqual(motion["pose_frechet_distance"], cli["pose_frechet_distance"], places=6)
        self.assertGreater(motion["generated"]["arm_speed_deg_s"], 0.0)


@unittest.skipUnless(SHARED_DATA and (SHARED_DATA / "speech").is_dir(), "no ../shared/data/speech")
class RealSpeech(unittest.TestCase):
    def test_generated_motion_on_real_speech_is_measured(self):
        if not has_generator():
            self.skipTest("gesturegen was built without libtorch")
        folder = scratch(self)
        speech = SHARED_DATA / "speech" / "beat2_2_scott_0_2_2"
        clip = folder / "scott.clip.json"
        run_cli("generate", "--audio", speech.with_suffix(".wav"), "--transcript", speech.with_suffix(".TextGrid"),
                "--out", clip)
        report = json.loads(run_cli("motion", clip, "--json").stdout)["generated"]
        self.assertGreater(report["frames"], 15 * 60)  # 62 s of speech
        self.assertGreater(report["arm_speed_deg_s"], 0.0)


if __name__ == "__main__":
    unittest.main()
