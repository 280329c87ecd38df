"""An artist's first session with the extension zip, inside a clean root: a Debian with only
Blender's `bpy` and the X11/GL libraries Blender itself needs (scripts/setup_clean_roots.sh), none
of gesturegen's packages. Run by tests/clean_root/run_journey.py through the Blender harness.

The zip installs through Blender's own extension installer; then, on the default character:
Generate from typed text (the bundled voice), from a WAV alone (its words recognised by the
bundled recogniser), from the same WAV with the words as a timed transcript (the same clip
again), apply a clip file, Export glTF (into $GESTUREGEN_JOURNEY_OUT, where the runner validates
it outside), undo, and install the zip again over itself (an update). Every library gesturegen loads must come from the installed extension."""
import json
import os
import pathlib
import sys
import tempfile
import unittest
import wave

import bpy
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "blender"))
import test_addon_support as support  # noqa: E402

OUT = pathlib.Path(os.environ["GESTUREGEN_JOURNEY_OUT"])
WORK = tempfile.TemporaryDirectory(prefix="gesturegen-journey-")
SENTENCE = support.FLITE_SENTENCE
SPEECH_WAV = pathlib.Path(WORK.name) / "speech.wav"  # the user's recording
support.flite_speech(SENTENCE, SPEECH_WAV)
INSTALLED = pathlib.Path(support.install_addon(WORK.name))
from gesturegen_blender import compat, native, stored_clip  # noqa: E402

gesturegen = native.module()


def loaded_libraries():
    """The files of the shared libraries mapped into this process."""
    with open("/proc/self/maps") as maps:
        return {line.split()[-1] for line in maps if ".so" in line.split()[-1]}


def sound_seconds(scene):
    strip = [s for s in compat.sequencer_strips(scene.sequence_editor) if s.type == "SOUND"][0]
    with wave.open(bpy.path.abspath(strip.sound.filepath)) as speech:
        return speech.getnframes() / speech.getframerate()


def clear_sound_strips(scene):
    if scene.sequence_editor:
        strips = compat.sequencer_strips(scene.sequence_editor)
        for strip in list(strips):
            strips.remove(strip)


# The bpy 4.2 wheel is built without Audaspace, Blender's sound library: a scene there can hold
# no sound strip, so the steps that put the speech on the timeline cannot run in it (Blender 4.2
# the program has Audaspace; bpy 4.5 and later have it).
needs_sound = unittest.skipUnless(bpy.app.build_options.audaspace,
                                  "this bpy is built without Audaspace: no sound strips")


class Journey(unittest.TestCase):
    """One session, in order: each step starts from what the one before left."""

    @classmethod
    def setUpClass(cls):
        folder = pathlib.Path(WORK.name) / "scene"
        folder.mkdir()
        bpy.ops.wm.save_as_mainfile(filepath=str(folder / "scene.blend"))  # words files go beside it
        cls.folder = folder
        bpy.context.scene.render.fps = 30
        for obj in list(bpy.data.objects):
            bpy.data.objects.remove(obj)

    def generate(self, **inputs):
        scene = bpy.context.scene
        clear_sound_strips(scene)
        bpy.context.view_layer.objects.active = self.character
        self.assertEqual(bpy.ops.gesturegen.generate(bonemap="default", **inputs), {"FINISHED"})
        keys = compat.action_fcurves(self.character.animation_data.action, self.character.animation_data)
        return stored_clip.load(self.character.animation_data.action)[0], len(keys[0].keyframe_points)

    def test_1_the_module_and_its_libraries_come_from_the_extension(self):
        self.assertTrue(pathlib.Path(gesturegen.__file__).resolve().is_relative_to(INSTALLED), gesturegen.__file__)
        self.assertIn(f"cpython-{sys.version_info.major}{sys.version_info.minor}", pathlib.Path(gesturegen.__file__).name)
        # libopenblasp: Debian's OpenBLAS (numpy, in bpy's venv, loads its own scipy_openblas).
        stems = ("libsndfile", "libespeak-ng", "libpocketsphinx", "libfftw3", "libopenblasp")
        ours = [path for path in loaded_libraries() if pathlib.Path(path).name.startswith(stems)]
        self.assertEqual({next(s for s in stems if pathlib.Path(p).name.startswith(s)) for p in ours}, set(stems))
        for path in ours:
            self.assertTrue(pathlib.Path(path).resolve().is_relative_to(INSTALLED), path)

    def test_2_add_default_character(self):
        self.assertEqual(bpy.ops.gesturegen.add_default_character(), {"FINISHED"})
        type(self).character = bpy.context.view_layer.objects.active
        self.assertEqual(self.character.type, "ARMATURE")
        self.assertTrue(any(o.type == "MESH" for o in bpy.data.objects))

    @needs_sound
    def test_3_generate_from_typed_text(self):
        clip, keys = self.generate(text="Hello, this is a short test of the gesture generator.")
        seconds = sound_seconds(bpy.context.scene)
        self.assertGreater(seconds, 1.5)
        self.assertGreaterEqual(keys, int((seconds - 1 / 15) * 30))
        self.assertGreater(float(np.ptp(clip["dir_vecs"], axis=0).max()), 0.05, "the arms move")

    @needs_sound
    def test_4_generate_from_a_wav_alone_and_with_its_words(self):
        clip, keys = self.generate(audio_path=str(SPEECH_WAV))
        with wave.open(str(SPEECH_WAV)) as speech:
            seconds = speech.getnframes() / speech.getframerate()
        self.assertGreaterEqual(keys, int((seconds - 1 / 15) * 30))
        words_files = list(self.folder.glob("gesturegen_words_*.json"))
        self.assertEqual(len(words_files), 1, list(self.folder.iterdir()))
        heard = {w["word"] for w in json.loads(words_files[0].read_text())}
        said = {w.strip(",.").lower() for w in SENTENCE.split()}
        self.assertGreaterEqual(len(heard & said), len(said) * 2 // 3, heard)
        # The words it heard, given back as a timed transcript, make the same clip.
        again, _ = self.generate(audio_path=str(SPEECH_WAV), transcript_path=str(words_files[0]))
        np.testing.assert_allclose(again["dir_vecs"], clip["dir_vecs"], atol=1e-6)

    def test_5_apply_a_clip_file(self):
        path = pathlib.Path(WORK.name) / "applied.clip.json"
        gesturegen.write_clip(str(path), support.make_clip(31, seed=4), fps=15.0, frame="dataset")
        clip, keys = self.generate(clip_path=str(path), body_collision=False)
        np.testing.assert_allclose(clip["dir_vecs"], gesturegen.read_clip(str(path))["dir_vecs"], atol=1e-6)
        self.assertEqual(keys, 61)  # 31 frames at 15 fps, keyed at 30

    def test_6_export_gltf(self):
        bpy.context.view_layer.objects.active = self.character
        out = OUT / "journey.glb"
        self.assertEqual(bpy.ops.gesturegen.export_gltf(filepath=str(out)), {"FINISHED"})
        self.assertEqual(out.read_bytes()[:4], b"glTF")

    @needs_sound
    def test_7_undo_brings_the_previous_gesture_back(self):
        name = self.character.name

        def keys():  # undo reloads the data: look the armature up again each time
            arm = bpy.data.objects[name]
            return len(compat.action_fcurves(arm.animation_data.action, arm.animation_data)[0].keyframe_points)

        window = bpy.context.window_manager.windows[0]
        with bpy.context.temp_override(window=window):
            bpy.ops.ed.undo_push(message="before")
            before = keys()  # the applied clip's 61
            bpy.context.view_layer.objects.active = bpy.data.objects[name]
            self.assertEqual(bpy.ops.gesturegen.generate("EXEC_DEFAULT", True, text="And one more.",
                                                         bonemap="default"), {"FINISHED"})
            self.assertNotEqual(keys(), before)
            self.assertEqual(bpy.ops.ed.undo(), {"FINISHED"})
        self.assertEqual(keys(), before)

    def test_8_install_over_the_installed_one(self):
        """An update: the same id installed again replaces the folder and stays enabled."""
        result = bpy.ops.extensions.package_install_files(filepath=os.environ["GESTUREGEN_ADDON_ZIP"],
                                                          repo="user_default", enable_on_install=True)
        self.assertEqual(result, {"FINISHED"})
        self.assertIn(support.ADDON_MODULE, bpy.context.preferences.addons)
        self.assertTrue((INSTALLED / "gesturegen.libs" / "bundled.json").is_file())
        self.assertEqual(bpy.ops.gesturegen.add_default_character(), {"FINISHED"})


if __name__ == "__main__":
    support.run(Journey)
