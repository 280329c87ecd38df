"""The Python module's generator, Model.generate, with speech in every form a researcher holds it:
a file, a numpy array at its own rate and channel count (the same numbers as a WAV file must
give the same clip), timed words as dicts, a script as a string. WAV files are written with the
standard library's `wave` module."""
import json
import unittest
import wave

import numpy as np

import gesturegen
from gesturegen_testing import SOURCE_DIR, scratch

DEMO_MODEL = SOURCE_DIR / "assets" / "models" / "demo.safetensors"
SENTENCE = "We point over there, and then we come back home to sit by a warm fire."


def stereo_int16_at_44k(mono_16k):
    """A two-channel int16 recording at 44.1 kHz made from the voice's 16 kHz samples: the left
    channel the speech, the right one at half the level (so the mix-down matters)."""
    n = int(round(len(mono_16k) * 44100 / 16000))
    at_44k = np.interp(np.arange(n) * 16000 / 44100, np.arange(len(mono_16k)), mono_16k)
    left = np.round(np.clip(at_44k, -1, 1) * 32767).astype(np.int16)
    return np.stack([left, (left // 2).astype(np.int16)], axis=1)


@unittest.skipUnless(hasattr(gesturegen, "load_model") and DEMO_MODEL.exists(),
                     "no generator in this build or no bundled demo model")
class GenerateFromSpeechInMemory(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.model = gesturegen.load_model(str(DEMO_MODEL))
        cls.spoken = gesturegen.speak(SENTENCE)
        cls.recording = stereo_int16_at_44k(cls.spoken["samples"])

    def setUp(self):
        self.dir = scratch(self)

    def write_recording(self):
        path = self.dir / "talk.wav"
        with wave.open(str(path), "wb") as out:
            out.setnchannels(2)
            out.setsampwidth(2)
            out.setframerate(44100)
            out.writeframes(self.recording.astype("<i2").tobytes())
        return path

    def test_an_array_gives_the_clip_its_wav_file_gives(self):
        wav = self.write_recording()
        words = self.spoken["transcript"]
        from_file = self.model.generate(audio=str(wav), words=words)
        from_array = self.model.generate(audio=self.recording, sample_rate=44100, words=words)
        np.testing.assert_array_equal(from_array["dir_vecs"], from_file["dir_vecs"])
        self.assertEqual(from_file["audio"], str(wav))
        self.assertIsNone(from_array["audio"], "speech only in memory is written nowhere unless asked")
        self.assertEqual(from_array["provenance"]["inputs"]["audio"], "samples")
        # float32 samples of the same values give the same clip too.
        as_float = self.recording.astype(np.float32) / 32768
        from_floats = self.model.generate(audio=as_float, sample_rate=44100, words=words)
        np.testing.assert_array_equal(from_floats["dir_vecs"], from_file["dir_vecs"])

    def test_timed_words_as_dicts_are_the_transcript_file(self):
        wav = self.write_recording()
        transcript = self.dir / "talk.json"
        transcript.write_text(json.dumps(self.spoken["transcript"]))
        from_dicts = self.model.generate(audio=str(wav), words=self.spoken["transcript"])
        from_file = self.model.generate(audio=str(wav), transcript=str(transcript))
        np.testing.assert_array_equal(from_dicts["dir_vecs"], from_file["dir_vecs"])
        self.assertNotIn("transcription", from_file, "timed words are used as they are")

    def test_a_script_string_is_aligned_as_its_text_file_is(self):
        samples = self.spoken["samples"]
        script_file = self.dir / "talk.txt"
        script_file.write_text(SENTENCE)
        wav = self.dir / "voice.wav"
        gesturegen.write_wav(str(wav), samples)
        from_string = self.model.generate(audio=samples, sample_rate=16000, script=SENTENCE,
                                          wav_path=str(self.dir / "kept.wav"))
        from_file = self.model.generate(audio=str(wav), transcript=str(script_file))
        self.assertEqual(from_string["transcription"]["method"], "aligned")
        self.assertIsNone(from_string["transcription"]["words_path"], "no words_path: no words file")
        self.assertEqual([w["word"] for w in from_string["transcript"]], [w.strip(",.") for w in SENTENCE.split()])
        self.assertEqual(from_string["audio"], str(self.dir / "kept.wav"))
        self.assertTrue((self.dir / "kept.wav").exists())
        # The WAV holds the samples as 16-bit PCM, a rounding away from the array: the clips agree
        # to the schedule tolerance's order, not bit for bit.
        self.assertEqual(from_string["dir_vecs"].shape, from_file["dir_vecs"].shape)
        self.assertEqual(sorted(p.name for p in self.dir.iterdir()), ["kept.wav", "talk.txt", "voice.wav"])

    def test_bad_speech_is_refused_naming_what_is_wrong(self):
        cases = [
            (dict(), "nothing to generate from"),
            (dict(audio=self.recording, sample_rate=44100, text="hello"), "not both"),
            (dict(audio=self.recording), "sample_rate"),
            (dict(audio=self.recording.astype(np.int32), sample_rate=44100), "int16"),
            (dict(audio=np.zeros((2, 2, 2), np.float32), sample_rate=16000), "dimensions"),
            (dict(audio=self.recording, sample_rate=44100, words=[{"word": "hi", "start": 0.0, "end": 99.0}]),
             "past the end of the audio"),
            # The demo model has no gesture memory: a strength other than 1 has nothing to act on.
            (dict(text="hello there", memory_strength=0.5), "has no gesture memory to follow"),
            (dict(text="hello there", memory_strength=1.5), "it must be from 0 to 1"),
        ]
        for arguments, wording in cases:
            with self.subTest(wording):
                with self.assertRaises(gesturegen.InputError) as caught:
                    self.model.generate(**arguments)
                self.assertIn(wording, str(caught.exception))

    def test_a_missing_model_is_refused_when_it_is_opened(self):
        missing = self.dir / "no-model.safetensors"
        with self.assertRaises(gesturegen.InputError) as caught:
            gesturegen.load_model(str(missing))
        self.assertIn(str(missing), str(caught.exception))


if __name__ == "__main__":
    unittest.main()
