"""`gesturegen evaluate` as a user runs it, on a small synthetic dataset with the bundled demo
model: the report's numbers equal the paper's metrics recomputed here (numpy, straight from the
equations) from the clips it saved; the ground truth scores e_syn = 0 against itself; an empty
split and a bad split name are refused. `gesturegen bench --quick` reports every measurement."""
import json
import pathlib
import tempfile
import unittest

import numpy as np

from gesturegen_testing import reference_metrics, run_cli, scratch
from test_generate_cli import DEMO_MODEL, has_generator


def setUpModule():
    global DATA_DIR, EMPTY_TEST_DIR, _tmp
    _tmp = tempfile.TemporaryDirectory(prefix="gesturegen-eval-")
    root = pathlib.Path(_tmp.name)
    run_cli("corpus", "synth", "--out", root / "corpus", "--clips", "6", "--seed", "5", "--speakers", "2")
    DATA_DIR = root / "data"
    run_cli("dataset", "build", "--source", root / "corpus", "--out", DATA_DIR, "--val", "0.2", "--test", "0.35")
    EMPTY_TEST_DIR = root / "no-test"
    run_cli("dataset", "build", "--source", root / "corpus", "--out", EMPTY_TEST_DIR, "--val", "0.2", "--test", "0")


def tearDownModule():
    _tmp.cleanup()


def read_dir_vecs(path):
    return np.asarray(json.loads(path.read_text())["dir_vecs"], dtype=np.float64)


@unittest.skipUnless(DEMO_MODEL.exists(), "no bundled demo model")
class Evaluate(unittest.TestCase):
    def setUp(self):
        if not has_generator():
            self.skipTest("gesturegen was built without libtorch")
        self.dir = scratch(self)

    def test_report_equals_the_metrics_of_its_saved_clips(self):
        report_path, clips = self.dir / "report.json", self.dir / "clips"
        run_cli("evaluate", "--data", DATA_DIR, "--split", "test", "--out", report_path, "--save-clips", clips)
        report = json.loads(report_path.read_text())
        generated = sorted(clips.glob("test-*.generated.clip.json"))
        self.assertEqual(len(generated), report["segments"])
        self.assertGreater(report["segments"], 2)
        e_syn, absdiv, truth_absdiv, abs_errors = [], {90: [], 120: []}, {90: [], 120: []}, []
        for path in generated:
            g = read_dir_vecs(path)
            r = read_dir_vecs(path.with_name(path.name.replace(".generated.", ".reference.")))
            self.assertEqual(g.shape, (34, 9, 3))
            s, a = reference_metrics(g, r)
            _, ta = reference_metrics(r, r)
            e_syn.append(s)
            abs_errors.append(np.abs(g[4:] - r[4:]).mean())
            for t in (90, 120):
                absdiv[t].append(a[t])
                truth_absdiv[t].append(ta[t])
        g_report = report["generated"]
        self.assertAlmostEqual(g_report["e_syn"], np.mean(e_syn), places=5)
        for t in (90, 120):
            self.assertAlmostEqual(g_report["e_absdiv"][str(t)], np.mean(absdiv[t]), places=5)
            self.assertAlmostEqual(g_report["e_div"][str(t)], np.mean(absdiv[t]) / np.mean(e_syn), places=3)
            self.assertAlmostEqual(report["ground_truth"]["e_absdiv"][str(t)], np.mean(truth_absdiv[t]), places=5)
        self.assertAlmostEqual(report["joint_mae"], np.mean(abs_errors), places=5)
        # The ground truth against itself: no synchronisation error, so e_div is undefined.
        self.assertEqual(report["ground_truth"]["e_syn"], 0.0)
        self.assertIsNone(report["ground_truth"]["e_div"]["90"])
        self.assertGreater(report["fgd"], 0.0)
        self.assertGreater(report["segments_per_s"], 0.0)

    def test_fgd_of_a_model_measured_in_its_own_feature_space_is_the_default(self):
        a, b = self.dir / "a.json", self.dir / "b.json"
        run_cli("evaluate", "--data", DATA_DIR, "--split", "val", "--out", a, "--threshold", "60")
        run_cli("evaluate", "--data", DATA_DIR, "--split", "val", "--out", b, "--threshold", "60",
                "--feature-model", DEMO_MODEL)
        ra, rb = json.loads(a.read_text()), json.loads(b.read_text())
        self.assertEqual(list(ra["generated"]["e_absdiv"]), ["60"])
        self.assertEqual(ra["fgd"], rb["fgd"])
        self.assertEqual(ra["generated"], rb["generated"])

    def test_an_empty_split_and_a_bad_split_name_are_refused(self):
        out = self.dir / "r.json"
        r = run_cli("evaluate", "--data", EMPTY_TEST_DIR, "--split", "test", "--out", out, check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("test", r.stderr)
        self.assertIn("no segments", r.stderr)
        self.assertFalse(out.exists())
        r = run_cli("evaluate", "--data", DATA_DIR, "--split", "tset", "--out", out, check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--split", r.stderr)
        r = run_cli("evaluate", "--data", DATA_DIR, "--model", self.dir / "missing.safetensors", "--out", out, check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("missing.safetensors", r.stderr)


@unittest.skipUnless(DEMO_MODEL.exists(), "no bundled demo model")
class Bench(unittest.TestCase):
    def test_quick_bench_reports_every_measurement(self):
        if not has_generator():
            self.skipTest("gesturegen was built without libtorch")
        out = scratch(self) / "bench.json"
        run_cli("bench", "--quick", "--min-seconds", "0.01", "--json", "--out", out)
        report = json.loads(out.read_text())
        self.assertGreater(report["gemm"]["gflop_per_s"], 0)
        for backbone in ("unet", "ast", "mixed"):
            for batch in ("1", "64"):
                self.assertGreater(report["segments_per_s"][backbone][batch], 0)
                self.assertGreater(report["generator_gflop_per_s"][backbone][batch], 0)
        # A bigger backbone does more work per segment.
        flops = report["generator_gflop_per_segment"]
        self.assertLess(flops["unet"], flops["mixed"])
        self.assertGreater(report["lookup"]["10000"]["ms_per_query"]["1"], 0)
        self.assertAlmostEqual(report["end_to_end"]["speech_s"], 60.0)
        self.assertAlmostEqual(report["end_to_end"]["real_time_factor"],
                               60.0 / report["end_to_end"]["wall_s"], places=6)


if __name__ == "__main__":
    unittest.main()
