"""`gesturegen transcribe`, the transcribe step of `generate`, and gesturegen.transcribe, on speech
the built-in voice makes (its own word times are the truth) and, for recognition, on flite's
(PocketSphinx's recogniser hears little of the built-in voice; see tests/unit/speech)."""
import json
import subprocess
import unittest

import numpy as np

import gesturegen
from gesturegen_testing import SOURCE_DIR, run_cli, scratch
from test_generate_cli import DEMO_MODEL, has_generator

# The voice speaks each of these words as one word event (no phrase folded: see voice.h).
SENTENCE = "We point over there, and then we come back home to sit by a warm fire."


def flite_wav(text, path):
    """`text` spoken by flite's awb voice into the WAV `path` (Debian's flite, scripts/setup.sh)."""
    subprocess.run(["flite", "-voice", "awb", "-t", text, "-o", str(path)], check=True)
    return path


class Transcribe(unittest.TestCase):
    def setUp(self):
        self.dir = scratch(self)
        self.speech = gesturegen.speak(SENTENCE)
        self.wav = self.dir / "speech.wav"
        gesturegen.write_wav(str(self.wav), self.speech["samples"])
        self.script = self.dir / "script.txt"
        self.script.write_text(SENTENCE + "\n")

    def test_a_script_is_aligned_and_written_as_json_and_textgrid(self):
        out, grid = self.dir / "words.json", self.dir / "words.TextGrid"
        result = run_cli("transcribe", "--audio", self.wav, "--text", self.script, "--out", out, "--textgrid", grid)
        self.assertIn("aligned", result.stdout)
        words = json.loads(out.read_text())
        truth = self.speech["transcript"]
        self.assertEqual([w["word"] for w in words], [w["word"] for w in truth])
        # The voice's times: starts within 100 ms, ends within 200 ms (its word ends include a final
        # stop's closure; tests/unit/speech/test_transcription.cpp measures both).
        for got, expected in zip(words, truth):
            self.assertLess(abs(got["start"] - expected["start"]), 0.10, got)
            self.assertLess(abs(got["end"] - expected["end"]), 0.20, got)
        # The TextGrid reads back (through our reader) to the same words and times.
        back = gesturegen.read_transcript(str(grid))
        self.assertEqual([(w["word"], w["start"], w["end"]) for w in back],
                         [(w["word"], w["start"], w["end"]) for w in words])
        self.assertIn('name = "words"', grid.read_text())

    def test_python_gives_the_same_words_as_the_cli(self):
        out = self.dir / "words.json"
        run_cli("transcribe", "--audio", self.wav, "--text", self.script, "--out", out)
        result = gesturegen.transcribe(str(self.wav), text=SENTENCE)
        self.assertEqual(result["method"], "aligned")
        self.assertEqual([(w["word"], w["start"], w["end"]) for w in result["words"]],
                         [(w["word"], w["start"], w["end"]) for w in json.loads(out.read_text())])
        self.assertTrue(all(w["source"] == "dictionary" for w in result["words"]))
        # The samples themselves at another rate (each sample twice: 32 kHz) give the same times
        # to within a frame or two.
        samples = np.repeat(np.asarray(self.speech["samples"]), 2)
        at_32k = gesturegen.transcribe(samples, text=SENTENCE.split(), sample_rate=32000)
        for a, b in zip(at_32k["words"], result["words"]):
            self.assertEqual(a["word"], b["word"])
            self.assertLess(abs(a["start"] - b["start"]), 0.03, (a, b))

    def test_without_a_script_the_words_are_recognised(self):
        wav, out = flite_wav(SENTENCE, self.dir / "flite.wav"), self.dir / "heard.json"
        result = run_cli("transcribe", "--audio", wav, "--out", out)
        self.assertIn("recognised", result.stdout)
        heard = json.loads(out.read_text())
        said = {w.strip(",.").lower() for w in SENTENCE.split()}
        self.assertGreaterEqual(len({w["word"] for w in heard} & said), len(said) * 2 // 3, heard)
        self.assertEqual(heard, sorted(heard, key=lambda w: w["start"]))

    def test_a_script_of_other_words_is_refused_naming_it(self):
        other = self.dir / "other.txt"
        other.write_text("Our committee met on a rainy Tuesday to discuss the budget for books, computers and "
                         "the teachers of the village school.")
        result = run_cli("transcribe", "--audio", self.wav, "--text", other, "--out", self.dir / "x.json", check=False)
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn("other.txt", result.stderr)
        self.assertIn("does not match the audio", result.stderr)
        self.assertFalse((self.dir / "x.json").exists())
        with self.assertRaises(gesturegen.InputError):
            gesturegen.transcribe(str(self.wav), text=other.read_text())

    @unittest.skipUnless(DEMO_MODEL.exists(), "no bundled demo model")
    def test_generate_aligns_a_plain_text_transcript_and_says_so(self):
        if not has_generator():
            self.skipTest("gesturegen was built without libtorch")
        clip_path = self.dir / "take.clip.json"
        result = run_cli("generate", "--audio", self.wav, "--transcript", self.script, "--out", clip_path)
        self.assertIn("aligned its words", result.stdout)
        words = json.loads((self.dir / "take.words.json").read_text())
        clip = gesturegen.read_clip(str(clip_path))
        self.assertEqual([w["word"] for w in clip["transcript"]], [w["word"] for w in words])
        self.assertEqual(len(words), len(self.speech["transcript"]))


if __name__ == "__main__":
    unittest.main()
