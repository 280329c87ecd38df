"""`gesturegen evaluate` as a user runs it, on a small synthetic dataset with the bundled demo
model: the report's numbers (the paper's metrics, the jitter ratio, the semantic error from the
corpus's gesture provenance) equal their recomputation here (numpy, straight from the
definitions) from the clips it saved; the ground truth scores e_syn = 0 against itself; the
memory readouts change what the generator makes, per segment and long-form (where a shuffled unit
takes the read of another clip's unit, each once); the long-form corpus evaluation scores exactly
what `gesturegen generate` makes; an empty split, a bad split name and an option the mode does not
read are refused.
`gesturegen bench --quick` reports every measurement."""
import json
import pathlib
import tempfile
import unittest

import numpy as np

from gesturegen_testing import reference_metrics, run_cli, scratch
from test_generate_cli import DEMO_MODEL, has_generator


def setUpModule():
    global CORPUS_DIR, DATA_DIR, EMPTY_TEST_DIR, _tmp
    _tmp = tempfile.TemporaryDirectory(prefix="gesturegen-eval-")
    root = pathlib.Path(_tmp.name)
    CORPUS_DIR = root / "corpus"
    run_cli("corpus", "synth", "--out", root / "corpus", "--clips", "6", "--seed", "5", "--speakers", "2")
    DATA_DIR = root / "data"
    run_cli("dataset", "build", "--source", root / "corpus", "--out", DATA_DIR, "--val", "0.2", "--test", "0.35")
    EMPTY_TEST_DIR = root / "no-test"
    run_cli("dataset", "build", "--source", root / "corpus", "--out", EMPTY_TEST_DIR, "--val", "0.2", "--test", "0")


def tearDownModule():
    _tmp.cleanup()


def read_dir_vecs(path):
    return np.asarray(json.loads(path.read_text())["dir_vecs"], dtype=np.float64)


ARM_BONES = [4, 5, 7, 8]
MIRROR = [0, 1, 2, 6, 7, 8, 3, 4, 5]


def arm_angles(a, b):
    """Mean angle in degrees of the four arm bones, frame by frame (a, b: frames × 9 × 3)."""
    a, b = a[:, ARM_BONES], b[:, ARM_BONES]
    cos = np.sum(a * b, axis=2) / (np.linalg.norm(a, axis=2) * np.linalg.norm(b, axis=2))
    return np.degrees(np.arccos(np.clip(cos, -1, 1))).mean(axis=1)


def mirrored(poses):
    return poses[:, MIRROR] * np.array([-1.0, 1.0, 1.0])


def hold_windows(clip_path):
    """(class, one-handed, first frame, last frame) of each lexicon gesture's hold."""
    gestures = json.loads(clip_path.read_text())["provenance"]["gestures"]
    return [(g["gesture"], g["arms"] != "both", int(np.ceil(g["stroke_end"] * 15 - 1e-9)),
             int(np.floor(g["hold_end"] * 15 + 1e-9))) for g in gestures if g["gesture"] != "beat"]


def reference_semantic(items, still):
    """items: (generated, truth, windows, offset, first scored) → (error, still error), the mean over
    windows; a one-handed window takes the better of the truth and its mirror image."""
    errors, still_errors = [], []
    for generated, truth, windows, offset, first_scored in items:
        for _, one_handed, first, last in windows:
            a, b = max(first, offset + first_scored), min(last, offset + len(truth) - 1)
            if a > b:
                continue
            g, t = generated[a - offset:b - offset + 1], truth[a - offset:b - offset + 1]
            s = np.repeat(still[None], len(t), axis=0)
            readings = [t, mirrored(t)] if one_handed else [t]
            errors.append(min(arm_angles(g, r).mean() for r in readings))
            still_errors.append(min(arm_angles(s, r).mean() for r in readings))
    return np.mean(errors), np.mean(still_errors)


def mean_pose(sequences):
    total = np.sum([s.sum(axis=0) for s in sequences], axis=0)
    return total / np.linalg.norm(total, axis=1, keepdims=True)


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

    def test_semantic_error_and_jitter_ratio_equal_their_recomputation_from_the_saved_clips(self):
        report_path, clips = self.dir / "report.json", self.dir / "clips"
        run_cli("evaluate", "--data", DATA_DIR, "--split", "all", "--out", report_path, "--save-clips", clips)
        report = json.loads(report_path.read_text())
        items, truths, jitter = [], [], {"g": [], "t": []}
        for path in sorted(clips.glob("*.generated.clip.json")):
            provenance = json.loads(path.read_text())["provenance"]
            g = read_dir_vecs(path)
            r = read_dir_vecs(path.with_name(path.name.replace(".generated.", ".reference.")))
            windows = hold_windows(CORPUS_DIR / f"{provenance['source_clip']}.clip.json")
            items.append((g, r, windows, provenance["first_frame"], 4))
            truths.append(r)
            jitter["g"].append(reference_metrics(g, r)[1][90])
            jitter["t"].append(reference_metrics(r, r)[1][90])
        error, still = reference_semantic(items, mean_pose(truths))
        semantic = report["semantic"]
        self.assertGreater(semantic["windows"], 3)
        self.assertAlmostEqual(semantic["error_deg"], error, places=3)
        self.assertAlmostEqual(semantic["mean_pose_error_deg"], still, places=3)
        self.assertAlmostEqual(semantic["ratio"], error / still, places=4)
        self.assertEqual(sum(c["windows"] for c in semantic["classes"].values()), semantic["windows"])
        self.assertAlmostEqual(report["jitter_ratio"], np.sum(jitter["g"]) / np.sum(jitter["t"]), places=5)
        self.assertEqual(report["memory"], "normal")

    def test_shuffled_and_zeroed_memory_change_what_the_generator_makes(self):
        outputs = {}
        for mode in ("normal", "shuffled", "zeroed"):
            out, clips = self.dir / f"{mode}.json", self.dir / mode
            run_cli("evaluate", "--data", DATA_DIR, "--split", "all", "--memory", mode, "--out", out, "--save-clips", clips)
            self.assertEqual(json.loads(out.read_text())["memory"], mode)
            outputs[mode] = np.stack([read_dir_vecs(p) for p in sorted(clips.glob("*.generated.clip.json"))])
        self.assertFalse(np.allclose(outputs["normal"], outputs["zeroed"]))
        self.assertFalse(np.allclose(outputs["normal"], outputs["shuffled"]))
        r = run_cli("evaluate", "--data", DATA_DIR, "--memory", "scrambled", "--out", self.dir / "bad.json", check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--memory", r.stderr)

    def test_long_form_corpus_evaluation_is_what_generate_makes_scored_whole(self):
        report_path, clips = self.dir / "long.json", self.dir / "long"
        run_cli("evaluate", "--corpus", CORPUS_DIR, "--out", report_path, "--save-clips", clips, "--max-clips", "3")
        report = json.loads(report_path.read_text())
        self.assertEqual(report["mode"], "long-form")
        self.assertEqual(report["clips"], 3)
        names = sorted(p.name[:-len(".clip.json")] for p in CORPUS_DIR.glob("*.clip.json"))[:3]
        items, truths, jitter = [], [], {"g": [], "t": []}
        for name in names:
            g = read_dir_vecs(clips / f"{name}.generated.clip.json")
            # The same clip as a user gets it from gesturegen generate.
            made = self.dir / f"{name}.user.clip.json"
            run_cli("generate", "--audio", CORPUS_DIR / f"{name}.wav", "--transcript", CORPUS_DIR / f"{name}.json",
                    "--out", made)
            user = read_dir_vecs(made)
            t = read_dir_vecs(CORPUS_DIR / f"{name}.clip.json")
            n = min(len(user), len(t))
            self.assertEqual(len(g), n)
            np.testing.assert_allclose(g, user[:n], atol=1e-5)
            items.append((g, t[:n], hold_windows(CORPUS_DIR / f"{name}.clip.json"), 0, 0))
            truths.append(t[:n])
            jitter["g"].append(reference_metrics(g, t[:n])[1][90])
            jitter["t"].append(reference_metrics(t[:n], t[:n])[1][90])
        error, still = reference_semantic(items, mean_pose(truths))
        self.assertAlmostEqual(report["semantic"]["error_deg"], error, places=3)
        self.assertAlmostEqual(report["semantic"]["mean_pose_error_deg"], still, places=3)
        self.assertAlmostEqual(report["jitter_ratio"], np.mean(jitter["g"]) / np.mean(jitter["t"]), places=5)
        r = run_cli("evaluate", "--data", DATA_DIR, "--corpus", CORPUS_DIR, "--out", self.dir / "x.json", check=False)
        self.assertEqual(r.returncode, 2, r.stderr)

    def test_long_form_memory_readouts_take_another_clips_reads_or_none(self):
        clips_of, reports = {}, {}
        for mode in ("normal", "shuffled", "zeroed"):
            out, folder = self.dir / f"long-{mode}.json", self.dir / f"long-{mode}"
            run_cli("evaluate", "--corpus", CORPUS_DIR, "--memory", mode, "--max-clips", "3", "--out", out,
                    "--save-clips", folder)
            reports[mode] = json.loads(out.read_text())
            self.assertEqual(reports[mode]["memory"], mode)
            clips_of[mode] = {p.name[:-len(".generated.clip.json")]: json.loads(p.read_text())
                              for p in sorted(folder.glob("*.generated.clip.json"))}
        names = sorted(clips_of["normal"])
        self.assertEqual(len(names), 3)
        self.assertNotIn("memory_readout", clips_of["normal"][names[0]]["provenance"])
        # Shuffled: every unit of every clip takes the read of a unit of another clip, and the
        # reads taken are exactly the units there are, each once (a permutation).
        units, taken = [], []
        for name in names:
            readout = clips_of["shuffled"][name]["provenance"]["memory_readout"]
            self.assertEqual(readout["mode"], "shuffled")
            frames = len(clips_of["shuffled"][name]["dir_vecs"])
            self.assertGreaterEqual(len(readout["units"]), 1 + max(0, int(np.ceil((frames - 34) / 30))))
            self.assertEqual([u["unit"] for u in readout["units"]], list(range(len(readout["units"]))))
            for u in readout["units"]:
                self.assertNotEqual(u["from_clip"], name)
                units.append((name, u["unit"]))
                taken.append((u["from_clip"], u["from_unit"]))
        self.assertEqual(sorted(units), sorted(taken))
        for name in names:
            self.assertEqual(clips_of["zeroed"][name]["provenance"]["memory_readout"], {"mode": "zeroed"})
        # Each readout changes what the generator makes.
        motion = {mode: np.concatenate([np.asarray(clips_of[mode][n]["dir_vecs"]) for n in names])
                  for mode in clips_of}
        self.assertFalse(np.allclose(motion["normal"], motion["shuffled"]))
        self.assertFalse(np.allclose(motion["normal"], motion["zeroed"]))
        # A corpus of one clip has no other clip to shuffle with.
        r = run_cli("evaluate", "--corpus", CORPUS_DIR, "--memory", "shuffled", "--max-clips", "1",
                    "--out", self.dir / "one.json", check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--memory", r.stderr)
        self.assertFalse((self.dir / "one.json").exists())

    def test_an_option_the_mode_does_not_read_is_refused(self):
        for mode, option in ((("--corpus", CORPUS_DIR), ("--split", "val")),
                             (("--corpus", CORPUS_DIR), ("--batch-size", "8")),
                             (("--corpus", CORPUS_DIR), ("--feature-model", DEMO_MODEL)),
                             (("--corpus", CORPUS_DIR), ("--provenance", CORPUS_DIR)),
                             (("--data", DATA_DIR), ("--max-clips", "2"))):
            out = self.dir / "refused.json"
            r = run_cli("evaluate", *mode, *option, "--out", out, check=False)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(option[0], r.stderr)
            self.assertIn(f"not read by {mode[0]}", r.stderr)
            self.assertFalse(out.exists())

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
        # The search breadth sweep: each ef's speed and agreement on the same graph.
        sweep = report["lookup"]["10000"]["search_candidates_sweep"]
        self.assertEqual(sorted(sweep, key=int), ["64", "128", "256", "512", "1024"])
        for at in sweep.values():
            self.assertGreater(at["indexed_ms_per_query"], 0)
            self.assertTrue(0 <= at["recall_at_k"] <= 1)
            # A tie within float rounding counts as agreement, so never below the same-slot rate.
            self.assertGreaterEqual(at["first_neighbour_agreement"], at["first_slot_agreement"])
        self.assertAlmostEqual(report["end_to_end"]["speech_s"], 60.0)
        self.assertAlmostEqual(report["end_to_end"]["real_time_factor"],
                               60.0 / report["end_to_end"]["wall_s"], places=6)
        self.assertAlmostEqual(report["end_to_end"]["short_speech_s"], 2.0)
        self.assertGreater(report["end_to_end"]["with_transcript_wall_s"], 0)
        self.assertGreater(report["end_to_end"]["short_with_transcript_wall_s"], 0)
        dictionary = report["dictionary"]
        self.assertEqual(dictionary["entries"], 100)
        self.assertGreater(dictionary["played"], 0)  # its phrases are words of the speech
        self.assertGreater(dictionary["with_s"], 0)
        self.assertEqual(dictionary["said_only"]["similar_phrases"], False)
        self.assertGreater(dictionary["said_only"]["played"], 0)

    def test_a_section_runs_alone_and_reports_only_its_own_keys(self):
        """bench is a table of sections, none reading another's numbers: text_features alone
        times the UNet generator it compares with, and no generator keys appear."""
        if not has_generator():
            self.skipTest("gesturegen was built without libtorch")
        out = scratch(self) / "bench.json"
        run_cli("bench", "--quick", "--min-seconds", "0.01", "--json", "--only", "text_features,gemm", "--out", out)
        report = json.loads(out.read_text())
        self.assertEqual(sorted(report), ["gemm", "machine", "text_features"])
        for batch in ("1", "64"):
            self.assertGreater(report["text_features"]["unet_generator_ms_per_unit"][batch], 0)
            self.assertGreater(report["text_features"]["hashed"]["ms_per_unit"][batch], 0)


if __name__ == "__main__":
    unittest.main()
