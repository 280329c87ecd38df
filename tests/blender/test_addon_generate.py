"""Generate from speech inside Blender (the optional tier: needs a module built with the
generator, `gesturegen.load_model`, and a model — GESTUREGEN_MODEL, else the bundled demo model).
Checks the keys cover the speech, the sound strip is the speech, and Blender's FK of the keys
follows the clip the add-on generated and kept on the Action (frames: test_addon_support).
Speech without a timed transcript is transcribed by the add-on (recognised, or typed text
aligned) and the words it wrote beside the .blend give `gesturegen generate` the same clip."""
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time
import unittest
import wave

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_addon_support as support  # noqa: E402

WORK = tempfile.TemporaryDirectory(prefix="gesturegen-addon-generate-")
INSTALLED = pathlib.Path(support.install_addon(WORK.name))
from gesturegen_blender import assets, compat, native, stored_clip  # noqa: E402

gesturegen = native.module()
MODEL = os.environ.get("GESTUREGEN_MODEL") or assets.demo_model()


def cli_environment():
    """The environment for `gesturegen generate` to make the clip the add-on made: the add-on
    runs the MiniLM weights its zip carries (float16, scripts/package_addon.sh), a checkout's CLI
    would take tools/models/minilm's float32 file, and a MiniLM model's clips differ by up to
    ~5e-4 between the two. So the CLI is pointed at the add-on's own weights."""
    env = dict(os.environ)
    weights = next(INSTALLED.rglob("minilm-f16.safetensors"), None)
    if weights is not None:
        env["GESTUREGEN_MINILM"] = str(weights)
    return env


SHARED = pathlib.Path(os.environ.get("GESTUREGEN_SHARED_DATA", support.SOURCE_DIR.parent / "shared" / "data"))


@unittest.skipUnless(hasattr(gesturegen, "load_model") and MODEL,
                     "no generator in this build or no model (set GESTUREGEN_MODEL)")
class GenerateFromSpeech(unittest.TestCase):
    def generate(self, **inputs):
        for obj in list(bpy.data.objects):
            bpy.data.objects.remove(obj)
        bpy.context.scene.render.fps = 30
        arm = support.build_armature("speaker", support.mixamo_bones())
        self.assertEqual(bpy.ops.gesturegen.generate(model_path=MODEL, **inputs), {"FINISHED"})
        return arm

    def check(self, arm, speech_seconds):
        scene = bpy.context.scene
        strips = [s for s in compat.sequencer_strips(scene.sequence_editor) if s.type == "SOUND"]
        self.assertEqual(len(strips), 1)
        keys = len(compat.action_fcurves(arm.animation_data.action, arm.animation_data)[0].keyframe_points)
        # The clip covers the speech to within one 15 fps frame.
        self.assertGreaterEqual(keys, int((speech_seconds - 1 / 15) * 30))
        clip, bonemap, start = stored_clip.load(arm.animation_data.action)
        expected = support.expected_vectors(clip["dir_vecs"], arm, bonemap)
        for k in range(0, len(clip["dir_vecs"]), 7):
            for b, v in support.posed_vectors(arm, bonemap, start + 2 * k).items():
                self.assertLess(support.angle_deg(v, expected[k, b]), 1.5)

    def test_typed_text_spoken_by_the_voice(self):
        arm = self.generate(text="Hello, this is a short test of the gesture generator.")
        strip = [s for s in compat.sequencer_strips(bpy.context.scene.sequence_editor) if s.type == "SOUND"][0]
        with wave.open(bpy.path.abspath(strip.sound.filepath)) as speech:
            seconds = speech.getnframes() / speech.getframerate()
        self.check(arm, seconds)

    def generate_from_speech(self, wav, **inputs):
        """Generates from `wav` in a .blend saved in a fresh folder; returns the armature, the
        words the add-on wrote beside the .blend (gesturegen_words_*.json) and the speech's seconds."""
        folder = pathlib.Path(tempfile.mkdtemp(dir=WORK.name))
        bpy.ops.wm.save_as_mainfile(filepath=str(folder / "scene.blend"))
        arm = self.generate(audio_path=str(wav), **inputs)
        words_files = list(folder.glob("gesturegen_words_*.json"))
        self.assertEqual(len(words_files), 1, list(folder.iterdir()))
        with wave.open(str(wav)) as speech:
            seconds = speech.getnframes() / speech.getframerate()
        self.check(arm, seconds)
        return arm, words_files[0], seconds

    def same_clip_as_the_cli(self, arm, wav, words_file):
        cli = os.environ.get("GESTUREGEN_CLI")
        if not (cli and os.path.exists(cli)):
            return
        out = pathlib.Path(WORK.name) / "cli.clip.json"
        subprocess.run([cli, "generate", "--model", MODEL, "--audio", str(wav), "--transcript", str(words_file),
                        "--out", str(out)], check=True, env=cli_environment())
        clip, _, _ = stored_clip.load(arm.animation_data.action)
        np.testing.assert_allclose(clip["dir_vecs"], gesturegen.read_clip(str(out))["dir_vecs"], atol=1e-5)

    def test_speech_without_a_transcript_gets_its_words_recognised(self):
        sentence = support.FLITE_SENTENCE
        wav = pathlib.Path(WORK.name) / "flite.wav"
        support.flite_speech(sentence, wav)
        arm, words_file, _ = self.generate_from_speech(wav)
        heard = {w["word"] for w in json.loads(words_file.read_text())}
        said = {w.strip(",.").lower() for w in sentence.split()}
        self.assertGreaterEqual(len(heard & said), len(said) * 2 // 3, heard)
        self.same_clip_as_the_cli(arm, wav, words_file)

    def test_typed_text_beside_speech_is_aligned_to_it(self):
        sentence = "We point over there, and then we come back home to sit by a warm fire."
        wav = pathlib.Path(WORK.name) / "voice.wav"
        gesturegen.write_wav(str(wav), gesturegen.speak(sentence)["samples"])
        arm, words_file, seconds = self.generate_from_speech(wav, text=sentence)
        words = json.loads(words_file.read_text())
        self.assertEqual([w["word"] for w in words], [w.strip(",.") for w in sentence.split()])
        self.assertTrue(all(0 <= w["start"] < w["end"] <= seconds + 1e-6 for w in words), words)
        self.same_clip_as_the_cli(arm, wav, words_file)

    def test_a_sound_strip_of_the_scene_is_the_speech(self):
        """Speech the user already placed in the sequencer: its sound is generated for, the keys
        start where its sound starts, no second strip is added, and the clip is the CLI's."""
        sentence = "We point over there, and then we come back home to sit by a warm fire."
        spoken = gesturegen.speak(sentence)
        wav = pathlib.Path(WORK.name) / "strip.wav"
        gesturegen.write_wav(str(wav), spoken["samples"])
        words = pathlib.Path(WORK.name) / "strip.words.json"
        words.write_text(json.dumps(spoken["transcript"]))
        for obj in list(bpy.data.objects):
            bpy.data.objects.remove(obj)
        scene = bpy.context.scene
        scene.render.fps = 30
        editor = scene.sequence_editor or scene.sequence_editor_create()
        for strip in list(compat.sequencer_strips(editor)):
            compat.sequencer_strips(editor).remove(strip)
        dialogue = compat.sequencer_strips(editor).new_sound("dialogue", str(wav), 2, 40)
        # The other tests count the scene's sound strips: this one goes when the test ends.
        self.addCleanup(lambda: compat.sequencer_strips(editor).remove(dialogue))
        arm = support.build_armature("speaker", support.mixamo_bones())
        self.assertEqual(bpy.ops.gesturegen.generate(model_path=MODEL, sound_strip="dialogue",
                                                     transcript_path=str(words)), {"FINISHED"})
        strips = [s for s in compat.sequencer_strips(scene.sequence_editor) if s.type == "SOUND"]
        self.assertEqual([s.name for s in strips], ["dialogue"], "the user's strip is the speech; none is added")
        clip, _, start = stored_clip.load(arm.animation_data.action)
        self.assertEqual(start, 40)
        curve = compat.action_fcurves(arm.animation_data.action, arm.animation_data)[0]
        self.assertEqual(curve.keyframe_points[0].co[0], 40)
        cli = os.environ.get("GESTUREGEN_CLI")
        if cli and os.path.exists(cli):
            out = pathlib.Path(WORK.name) / "strip.clip.json"
            subprocess.run([cli, "generate", "--model", MODEL, "--audio", str(wav), "--transcript", str(words),
                            "--out", str(out)], check=True, env=cli_environment())
            np.testing.assert_allclose(clip["dir_vecs"], gesturegen.read_clip(str(out))["dir_vecs"], atol=1e-5)

    @unittest.skipUnless((SHARED / "speech").is_dir(), "no shared speech samples")
    def test_real_speech_with_textgrid_matches_the_cli(self):
        wav = next((SHARED / "speech").glob("*.wav"))
        textgrid = wav.with_suffix(".TextGrid")
        with wave.open(str(wav)) as speech:
            seconds = speech.getnframes() / speech.getframerate()
        began = time.perf_counter()
        arm = self.generate(audio_path=str(wav), transcript_path=str(textgrid))
        print(f"TIMING generate + apply {seconds:.1f} s of speech in Blender: {time.perf_counter() - began:.2f} s")
        self.check(arm, seconds)
        cli = os.environ.get("GESTUREGEN_CLI")
        if cli and os.path.exists(cli):  # the same inputs through `gesturegen generate` give the same clip
            out = pathlib.Path(WORK.name) / "cli.clip.json"
            subprocess.run([cli, "generate", "--model", MODEL, "--audio", str(wav), "--transcript", str(textgrid),
                            "--out", str(out)], check=True, env=cli_environment())
            clip, _, _ = stored_clip.load(arm.animation_data.action)
            np.testing.assert_allclose(clip["dir_vecs"], gesturegen.read_clip(str(out))["dir_vecs"], atol=1e-5)


if __name__ == "__main__":
    support.run(GenerateFromSpeech)
