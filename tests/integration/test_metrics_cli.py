"""`gesturegen metrics` against the paper's equations computed independently with numpy."""
import json
import unittest

import numpy as np

from gesturegen_testing import (reference_metrics, run_cli, scratch, wobbling_dir_vecs,
                                write_clip_json)


class MetricsCli(unittest.TestCase):
    def setUp(self):
        self.dir = scratch(self)
        self.generated = write_clip_json(self.dir / "g.clip.json", wobbling_dir_vecs(120, seed=1, amplitude=0.5))
        self.reference = write_clip_json(self.dir / "r.clip.json", wobbling_dir_vecs(120, seed=2))

    def test_json_output_matches_independent_computation(self):
        out = run_cli("metrics", "--generated", self.generated, "--reference", self.reference,
                      "--threshold", 30, "--threshold", 90, "--json")
        report = json.loads(out.stdout)
        g = json.loads(self.generated.read_text())["dir_vecs"]
        r = json.loads(self.reference.read_text())["dir_vecs"]
        e_syn, absdiv = reference_metrics(g, r, thresholds=(30, 90))
        self.assertAlmostEqual(report["e_syn"], e_syn, places=6)
        for t in (30, 90):
            self.assertAlmostEqual(report["e_absdiv"][str(t)], absdiv[t], places=9)
            self.assertAlmostEqual(report["e_div"][str(t)], absdiv[t] / e_syn, places=3)
        self.assertGreater(absdiv[30], 0.0, "the test sequence must actually change direction")

    def test_default_thresholds_are_90_and_120(self):
        report = json.loads(run_cli("metrics", "--generated", self.generated, "--reference",
                                    self.reference, "--json").stdout)
        self.assertEqual(sorted(report["e_absdiv"]), ["120", "90"])

    def test_ground_truth_against_itself_has_zero_e_syn_and_null_e_div(self):
        report = json.loads(run_cli("metrics", "--generated", self.reference, "--reference",
                                    self.reference, "--json").stdout)
        self.assertEqual(report["e_syn"], 0.0)
        self.assertIsNone(report["e_div"]["90"])

    def test_table_output_is_readable(self):
        out = run_cli("metrics", "--generated", self.generated, "--reference", self.reference).stdout
        self.assertIn("e_syn", out)
        self.assertIn("e_absdiv", out)

    def test_unequal_lengths_are_refused(self):
        short = write_clip_json(self.dir / "short.clip.json", wobbling_dir_vecs(50, seed=3))
        result = run_cli("metrics", "--generated", short, "--reference", self.reference, check=False)
        self.assertEqual(result.returncode, 2)
        self.assertIn("short.clip.json", result.stderr)
        self.assertIn("lengths must be equal", result.stderr)

    def test_bad_clips_are_refused_naming_the_file_and_field(self):
        vecs = wobbling_dir_vecs(120, seed=4)
        cases = {
            "nan": (lambda d: d.__setitem__("dir_vecs", [[[float("nan"), 0, 1]] * 9] * 120), "NaN"),
            "long": (lambda d: d["dir_vecs"][7].__setitem__(2, [0, 0, 2.0]), "dir_vecs[7][2]"),
            "skeleton": (lambda d: d.__setitem__("skeleton", "smplx"), "skeleton"),
            "missing": (lambda d: d.pop("dir_vecs"), "dir_vecs"),
        }
        for name, (mutate, field) in cases.items():
            with self.subTest(name):
                doc = {"format": "gesturegen-clip", "version": 1, "fps": 15, "skeleton": "ted10",
                       "frame": "dataset", "dir_vecs": vecs.tolist()}
                mutate(doc)
                path = self.dir / f"{name}.clip.json"
                path.write_text(json.dumps(doc))
                result = run_cli("metrics", "--generated", path, "--reference", self.reference, check=False)
                self.assertEqual(result.returncode, 2, result.stderr)
                self.assertIn(f"{name}.clip.json", result.stderr)
                self.assertIn(field, result.stderr)

    def test_missing_file_is_refused(self):
        result = run_cli("metrics", "--generated", self.dir / "nope.clip.json", "--reference",
                         self.reference, check=False)
        self.assertEqual(result.returncode, 2)
        self.assertIn("nope.clip.json: no such file", result.stderr)

    def test_frames_of_either_kind_compare_equally(self):
        # Magnitudes and angles do not depend on the frame: a glTF-frame copy gives the same numbers.
        g = json.loads(self.generated.read_text())["dir_vecs"]
        flipped = np.asarray(g) * np.array([-1.0, -1.0, 1.0])
        gltf = write_clip_json(self.dir / "g_gltf.clip.json", flipped, frame="gltf")
        a = json.loads(run_cli("metrics", "--generated", self.generated, "--reference", self.reference, "--json").stdout)
        b = json.loads(run_cli("metrics", "--generated", gltf, "--reference", self.reference, "--json").stdout)
        self.assertAlmostEqual(a["e_syn"], b["e_syn"], places=6)
        self.assertEqual(a["e_absdiv"], b["e_absdiv"])


class CommandList(unittest.TestCase):
    def test_every_subcommand_of_the_design_is_listed_in_help(self):
        out = run_cli("--help").stdout
        for name in ["corpus", "dataset", "train", "generate", "evaluate", "metrics", "retarget",
                     "export-bvh", "import-bvh", "rig", "study", "bench", "demo"]:
            self.assertIn(name, out)


if __name__ == "__main__":
    unittest.main()
