"""`gesturegen generate` and `gesturegen demo` with the bundled demo model, as a user runs them."""
import json
import os
import pathlib
import shutil
import subprocess
import unittest
import wave

import numpy as np

import gesturegen
from gesturegen_testing import CLI, HOSTILE_NAME, SOURCE_DIR, hostile_scratch, run_cli, scratch

DEMO_MODEL = SOURCE_DIR / "assets" / "models" / "demo.safetensors"


def has_generator():
    """False for a gesturegen built without libtorch, whose model commands exit 3 (not in this
    build). Asked of `evaluate` with a missing dataset: with the generator that is bad input (2)."""
    probe = run_cli("evaluate", "--data", "/nonexistent/gesturegen-probe", "--out", "/nonexistent/r.json", check=False)
    return probe.returncode != 3


@unittest.skipUnless(DEMO_MODEL.exists(), "no bundled demo model")
class Generate(unittest.TestCase):
    def setUp(self):
        if not has_generator():
            self.skipTest("gesturegen was built without libtorch")
        self.dir = scratch(self)

    def test_text_is_spoken_and_the_clip_follows_the_speech(self):
        out = self.dir / "hello.clip.json"
        run_cli("generate", "--text", "Hello there, this is a short test of the voice.", "--out", out)
        clip = gesturegen.read_clip(str(out))
        wav = self.dir / "hello.wav"
        self.assertTrue(wav.exists(), "the spoken WAV is written beside the clip")
        with wave.open(str(wav)) as w:
            seconds = w.getnframes() / w.getframerate()
        self.assertEqual(clip["audio"], "hello.wav")
        self.assertLessEqual(abs(len(clip["dir_vecs"]) - seconds * 15), 1.0)
        np.testing.assert_allclose(np.linalg.norm(clip["dir_vecs"], axis=2), 1.0, atol=1e-5)
        self.assertGreater(float(np.abs(np.diff(clip["dir_vecs"], axis=0)).max()), 0.0, "it moves")
        self.assertIn("model", clip["provenance"])

    def test_the_same_input_gives_the_same_clip(self):
        a, b = self.dir / "a.clip.json", self.dir / "b.clip.json"
        for path in (a, b):
            run_cli("generate", "--text", "Same words, same gestures.", "--out", path)
        self.assertEqual(json.loads(a.read_text())["dir_vecs"], json.loads(b.read_text())["dir_vecs"])

    def test_audio_with_a_transcript_and_audio_alone(self):
        speech = gesturegen.speak("We point over there and then we come back.")
        wav = self.dir / "speech.wav"
        gesturegen.write_wav(str(wav), speech["samples"])
        words = self.dir / "speech.json"
        words.write_text(json.dumps(speech["transcript"]))
        with_text, alone = self.dir / "t.clip.json", self.dir / "a.clip.json"
        run_cli("generate", "--audio", wav, "--transcript", words, "--out", with_text)
        run_cli("generate", "--audio", wav, "--no-transcribe", "--out", alone)
        self.assertFalse((self.dir / "a.words.json").exists(), "--no-transcribe transcribes nothing")
        g1, g2 = gesturegen.read_clip(str(with_text)), gesturegen.read_clip(str(alone))
        self.assertEqual(g1["dir_vecs"].shape, g2["dir_vecs"].shape)
        self.assertFalse(np.array_equal(g1["dir_vecs"], g2["dir_vecs"]), "the transcript reaches the model")

    def test_speech_with_a_plain_text_transcript_is_read_once_and_only_outputs_are_written(self):
        """The audio is opened and decoded once, the transcript read once, and nothing is written
        but the clip and the words the alignment found (no file written to be read back)."""
        sentence = "We point over there, and then we come back home to sit by a warm fire."
        inputs, out_dir, temp = self.dir / "in", self.dir / "out", self.dir / "tmp"
        for folder in (inputs, out_dir, temp):
            folder.mkdir()
        wav, script = inputs / "talk.wav", inputs / "talk.txt"
        gesturegen.write_wav(str(wav), gesturegen.speak(sentence)["samples"])
        script.write_text(sentence)
        out = out_dir / "talk.clip.json"
        trace = self.dir / "opens.trace"
        strace = shutil.which("strace")
        prefix = [strace, "-f", "-qq", "-e", "trace=open,openat,creat", "-o", str(trace)] if strace else []
        result = subprocess.run(prefix + [str(CLI), "generate", "--audio",
                                          str(wav), "--transcript", str(script), "--out", str(out)],
                                capture_output=True, text=True, env={**os.environ, "TMPDIR": str(temp)})
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(sorted(p.name for p in out_dir.iterdir()), ["talk.clip.json", "talk.words.json"])
        self.assertEqual(sorted(p.name for p in inputs.iterdir()), ["talk.txt", "talk.wav"])
        self.assertEqual(list(temp.iterdir()), [])
        words = json.loads((out_dir / "talk.words.json").read_text())
        self.assertEqual([w["word"] for w in words], [w.strip(",.") for w in sentence.split()])
        self.assertEqual(gesturegen.read_clip(str(out))["provenance"]["inputs"]["words"], "aligned")
        if strace:
            opened = trace.read_text()
            self.assertEqual(opened.count(f'"{wav}"'), 1, "the audio is opened once")
            self.assertEqual(opened.count(f'"{script}"'), 1, "the transcript is read once")
            self.assertNotIn('"' + str(out_dir / "talk.words.json") + '"', opened,
                             "the words are written (through a temporary file and a rename), never read back")

    def test_bad_input_is_refused(self):
        empty = self.dir / "empty.wav"
        with wave.open(str(empty), "wb") as w:
            w.setnchannels(1), w.setsampwidth(2), w.setframerate(16000)
        cases = [
            (["--audio", empty], "empty.wav"),
            (["--audio", self.dir / "missing.wav"], "missing.wav"),
            (["--model", self.dir / "nope.safetensors", "--text", "hi"], "nope.safetensors"),
        ]
        for args, named in cases:
            with self.subTest(named):
                result = run_cli("generate", *args, "--out", self.dir / "x.clip.json", check=False)
                self.assertEqual(result.returncode, 2, result.stderr)
                self.assertIn(named, result.stderr)
                self.assertFalse((self.dir / "x.clip.json").exists())

    def test_the_speech_options_are_checked_once_for_every_front_end(self):
        """generate and demo refuse what check_speech_request refuses, with its words, before
        anything is read or written (core/speech/speech.h; the Python module: test_model_python)."""
        wav = self.dir / "speech.wav"
        gesturegen.write_wav(str(wav), gesturegen.speak("Hello there.")["samples"])
        cases = [
            (["generate", "--out", self.dir / "x.clip.json"], "nothing to generate from"),
            (["generate", "--transcript", wav, "--out", self.dir / "x.clip.json"], "nothing to generate from"),
            (["generate", "--audio", wav, "--text", "hi", "--out", self.dir / "x.clip.json"], "not both"),
            (["demo", "--audio", wav, "--text", "hi", "--no-video", "--out", self.dir / "demo"], "not both"),
        ]
        for args, wording in cases:
            with self.subTest(args[0] + " " + wording):
                result = run_cli(*args, check=False)
                self.assertEqual(result.returncode, 2, result.stderr)
                self.assertIn("gesturegen: error: speech: audio/text: ", result.stderr)
                self.assertIn(wording, result.stderr)
        self.assertFalse((self.dir / "x.clip.json").exists())
        self.assertFalse((self.dir / "demo" / "demo.clip.json").exists())

    def test_a_missing_input_file_is_named_with_its_option(self):
        missing = self.dir / "missing.wav"
        for command in (("generate", "--audio", missing, "--out", self.dir / "x.clip.json"),
                        ("transcribe", "--audio", missing, "--out", self.dir / "x.json")):
            result = run_cli(*command, check=False)
            self.assertEqual(result.returncode, 2, result.stderr)
            self.assertIn(f"gesturegen: error: --audio {missing}: no such file", result.stderr)

    def test_a_transcript_nested_100000_deep_is_refused_by_name_not_a_crash(self):
        """Regression (issue #18): this transcript crashed generate with a segmentation fault."""
        wav = self.dir / "speech.wav"
        gesturegen.write_wav(str(wav), gesturegen.speak("Deep down.")["samples"])
        deep = self.dir / "deep.json"
        deep.write_text("[" * 100000 + "]" * 100000)
        out = self.dir / "deep.clip.json"
        result = run_cli("generate", "--audio", wav, "--transcript", deep, "--out", out, check=False)
        self.assertEqual(result.returncode, 2, result.stderr)  # a crash is a negative code (a signal)
        self.assertIn(f"gesturegen: error: --transcript {deep}: byte 65: nests arrays and objects more than 64 deep",
                      result.stderr)
        self.assertFalse(out.exists())

    def test_a_wav_cut_short_of_its_header_is_generated_to_with_a_warning(self):
        """Regression (issue #18): the header's data chunk claims ~4 GB, the file holds 64 bytes
        (2 ms); generate used it without a word. It still uses what is there (docs/robustness.md),
        and says once that the file is cut short."""
        wav = self.dir / "cut.wav"
        with wave.open(str(wav), "wb") as w:
            w.setnchannels(1), w.setsampwidth(2), w.setframerate(16000)
            w.writeframes(np.arange(0, 32000, 1000, dtype="<i2").tobytes())
        raw = bytearray(wav.read_bytes())
        self.assertEqual((raw[36:40], len(raw)), (b"data", 44 + 64))
        raw[40:44] = (0xFFFFFFF0).to_bytes(4, "little")
        wav.write_bytes(bytes(raw))
        out = self.dir / "cut.clip.json"
        result = run_cli("generate", "--audio", wav, "--no-transcribe", "--out", out, check=False)
        warnings = [line for line in result.stderr.splitlines() if line.startswith("gesturegen: warning:")]
        self.assertEqual(len(warnings), 1, result.stderr)
        self.assertIn(f"{wav}: data: the header declares 134217.728 s of audio", warnings[0])
        self.assertIn("0.002 s (64 bytes)", warnings[0])
        self.assertIn("cut short", warnings[0])
        self.assertEqual(result.returncode, 0, result.stderr)
        clip = gesturegen.read_clip(str(out))
        self.assertEqual(clip["audio"], str(wav))
        self.assertEqual(len(clip["dir_vecs"]), 1, "2 ms of speech is one frame at 15 fps")


@unittest.skipUnless(DEMO_MODEL.exists(), "no bundled demo model")
class Demo(unittest.TestCase):
    def test_demo_writes_the_character_animation_bvh_and_speech(self):
        if not has_generator():
            self.skipTest("gesturegen was built without libtorch")
        out = scratch(self) / "demo"
        run_cli("demo", "--out", out, "--text", "Look at this, and now at that.", "--no-video")
        for name in ("demo.wav", "demo.clip.json", "demo.glb", "demo.bvh"):
            self.assertTrue((out / name).stat().st_size > 0, name)
        clip = gesturegen.read_clip(str(out / "demo.clip.json"))
        bvh = (out / "demo.bvh").read_text()
        self.assertIn(f"Frames: {len(clip['dir_vecs'])}", bvh)
        validator = SOURCE_DIR / "tests" / "tools" / "validate_gltf.mjs"
        ran = subprocess.run([shutil.which("node") or "node", str(validator), str(out / "demo.glb")],
                             capture_output=True, text=True)
        self.assertEqual(ran.returncode, 0, ran.stdout + ran.stderr)
        report = json.loads(ran.stdout)
        self.assertEqual((report["errors"], report["warnings"]), (0, 0), report["messages"])

    @unittest.skipUnless(shutil.which("blender") and shutil.which("ffprobe"), "needs blender and ffprobe")
    def test_demo_renders_its_video_into_a_folder_with_a_hostile_name(self):
        """Blender starts from an argument vector, so quotes, $( ), ';', '%', '#' and non-ASCII
        in the input files' and the output folder's names reach the readers and the render script
        as they are, and run nothing."""
        if not has_generator():
            self.skipTest("gesturegen was built without libtorch")
        inputs = hostile_scratch(self)
        speech = gesturegen.speak("Look here.")
        wav, words, rig = inputs / "speech 'in'.wav", inputs / "words \"in\".json", inputs / "rig $(touch pwned).glb"
        gesturegen.write_wav(str(wav), speech["samples"])
        words.write_text(json.dumps(speech["transcript"]))
        shutil.copy(SOURCE_DIR / "assets" / "rigs" / "default.glb", rig)
        out = inputs / "demo out"
        run_cli("demo", "--out", out, "--audio", wav, "--transcript", words, "--rig", rig)
        for name in ("demo.clip.json", "demo.glb", "demo.bvh", "demo.mp4"):
            self.assertTrue((out / name).stat().st_size > 0, name)
        self.assertEqual(gesturegen.read_clip(str(out / "demo.clip.json"))["audio"], str(wav))
        probe = subprocess.run(["ffprobe", "-v", "error", "-show_entries", "stream=codec_type,codec_name,duration",
                                "-of", "json", str(out / "demo.mp4")], capture_output=True, text=True, check=True)
        streams = {s["codec_type"]: s for s in json.loads(probe.stdout)["streams"]}
        self.assertEqual((streams["video"]["codec_name"], streams["audio"]["codec_name"]), ("h264", "aac"))
        with wave.open(str(wav)) as w:
            seconds = w.getnframes() / w.getframerate()
        self.assertAlmostEqual(float(streams["video"]["duration"]), seconds, delta=0.12)
        for folder in (out, out.parent, out.parent.parent, pathlib.Path.cwd()):
            self.assertFalse((folder / "pwned").exists(), f"a command ran in {folder}")
        self.assertEqual(out.parent.name, HOSTILE_NAME)


if __name__ == "__main__":
    unittest.main()
