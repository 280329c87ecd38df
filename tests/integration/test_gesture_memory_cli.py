"""The gesture memory (docs/model.md "The gesture memory") as a user meets it on the command line:
a tiny gesture-memory model trained on a small synthetic corpus records its entries; `generate`
follows the entries its words retrieve, at the words' onsets, and names them in the clip's
provenance; `--memory-strength` scales what it follows (0: the audio alone); `evaluate --corpus
--memory shuffled|zeroed` changes what it makes; `evaluate --data --memory` and a strength for a
model without a gesture memory are refused by name."""
import json
import math
import pathlib
import tempfile
import unittest

import numpy as np

from gesturegen_testing import SOURCE_DIR, run_cli, scratch
from test_generate_cli import DEMO_MODEL, has_generator


def setUpModule():
    global CORPUS_DIR, DATA_DIR, MODEL, TRAIN_LOG, _tmp
    _tmp = tempfile.TemporaryDirectory(prefix="gesturegen-gm-")
    if not has_generator():  # a build without libtorch trains nothing; the class is skipped
        return
    root = pathlib.Path(_tmp.name)
    CORPUS_DIR, DATA_DIR = root / "corpus", root / "data"
    run_cli("corpus", "synth", "--out", CORPUS_DIR, "--clips", "6", "--seed", "5", "--speakers", "2")
    run_cli("dataset", "build", "--source", CORPUS_DIR, "--out", DATA_DIR, "--val", "0.2", "--test", "0.35")
    config = json.loads((SOURCE_DIR / "assets" / "configs" / "tiny.json").read_text())
    config.update(name="tiny-gesture-memory", text_features="hashed", dictionary={"enabled": False},
                  gesture_memory={"enabled": True, "entries": "dataset", "top_k": 2})
    config["training"].update(pose_ae_epochs=1, gan_epochs=2, adversarial_start_epoch=1)
    config_path = root / "config.json"
    config_path.write_text(json.dumps(config))
    trained = run_cli("train", "--config", config_path, "--data", DATA_DIR, "--out", root / "run", "--threads", "1")
    TRAIN_LOG = trained.stdout + trained.stderr  # the progress lines go to stderr
    MODEL = root / "run" / "model.safetensors"


def tearDownModule():
    _tmp.cleanup()


def first_clip():
    wav = sorted(CORPUS_DIR.glob("*.wav"))[0]
    return wav, wav.with_suffix(".json")


def onset_frame(start_s):
    """The first frame at 15 fps a word starting at start_s covers (core/text/frame_alignment.h)."""
    return math.ceil((start_s - 1e-6) * 15 - 1e-9)


@unittest.skipUnless(has_generator(), "this gesturegen has no generator")
class GestureMemoryCli(unittest.TestCase):
    def setUp(self):
        self.dir = scratch(self)

    def generate(self, *extra):
        wav, words = first_clip()
        out = self.dir / f"take{len(list(self.dir.iterdir()))}.clip.json"
        run_cli("generate", "--model", MODEL, "--audio", wav, "--transcript", words, "--out", out, *extra)
        return json.loads(out.read_text())

    def test_training_records_the_entries_and_their_words(self):
        self.assertIn("gesture memory:", TRAIN_LOG)
        config = json.loads((MODEL.parent / "config.json").read_text())["gesture_memory"]
        self.assertGreater(config["entries"], 0)
        self.assertTrue(config["words"])
        self.assertEqual(len(config["clips"]), 6)

    def test_generate_follows_entries_at_the_words_onsets_and_names_them(self):
        clip = self.generate()
        memory = clip["provenance"]["gesture_memory"]
        self.assertEqual(clip["provenance"]["memory_mode"], "gesture")
        self.assertEqual(memory["strength"], 1.0)
        onsets = {onset_frame(w["start"]) for w in clip["transcript"]}
        config = json.loads((MODEL.parent / "config.json").read_text())["gesture_memory"]
        self.assertTrue(memory["followed"])
        for followed in memory["followed"]:
            self.assertIn(followed["frame"], onsets)
            self.assertLessEqual(len(followed["entries"]), 2)
            for entry in followed["entries"]:
                self.assertIn(entry["from_clip"], config["clips"])
                self.assertIn(entry["from_word"], config["words"])

    def test_the_strength_scales_what_is_followed(self):
        full = np.asarray(self.generate()["dir_vecs"])
        half = self.generate("--memory-strength", "0.5")
        none = np.asarray(self.generate("--memory-strength", "0")["dir_vecs"])
        self.assertEqual(half["provenance"]["gesture_memory"]["strength"], 0.5)
        half = np.asarray(half["dir_vecs"])
        self.assertFalse(np.allclose(full, none))
        # Halfway in strength lies between the two (per frame, on average).
        self.assertLess(np.abs(half - full).mean(), np.abs(none - full).mean())
        r = run_cli("generate", "--model", MODEL, "--text", "hello", "--memory-strength", "1.5",
                    "--out", self.dir / "bad.clip.json", check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--memory-strength", r.stderr)

    def test_long_form_ablation_changes_what_it_makes_and_the_segment_ablation_is_refused(self):
        motion = {}
        for mode in ("normal", "shuffled", "zeroed"):
            folder = self.dir / mode
            run_cli("evaluate", "--model", MODEL, "--corpus", CORPUS_DIR, "--memory", mode, "--max-clips", "3",
                    "--out", self.dir / f"{mode}.json", "--save-clips", folder)
            report = json.loads((self.dir / f"{mode}.json").read_text())
            self.assertEqual(report["memory"], mode)
            motion[mode] = np.concatenate([np.asarray(json.loads(p.read_text())["dir_vecs"])
                                           for p in sorted(folder.glob("*.generated.clip.json"))])
        self.assertFalse(np.allclose(motion["normal"], motion["shuffled"]))
        self.assertFalse(np.allclose(motion["normal"], motion["zeroed"]))
        out = self.dir / "data.json"
        r = run_cli("evaluate", "--model", MODEL, "--data", DATA_DIR, "--memory", "zeroed", "--out", out, check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("long-form only", r.stderr)
        self.assertFalse(out.exists())

    def test_a_model_without_a_gesture_memory_refuses_a_strength(self):
        out = self.dir / "demo.clip.json"
        r = run_cli("generate", "--model", DEMO_MODEL, "--text", "hello there", "--memory-strength", "0.5",
                    "--out", out, check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("has no gesture memory to follow", r.stderr)
        self.assertFalse(out.exists())


if __name__ == "__main__":
    unittest.main()
