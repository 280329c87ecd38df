"""The Python module's audio front end: load_audio, log_mel, speak, write_wav.

WAV files are written here with the standard library's `wave` module (independent of the
C++ writer); the log-Mel is checked against numpy's own rfft-based computation of the
definition in DESIGN §8 (librosa 0.7 melspectrogram + power_to_db, reflect padding)."""
import math
import unittest
import warnings
import wave

import numpy as np

import gesturegen
from gesturegen_testing import scratch

RATE = 16000
N_FFT, HOP, N_MELS = 1024, 512, 128


def write_int16_wav(path, channels_by_samples, rate):
    """channels_by_samples: float array (channels, n) in [-1, 1]."""
    data = np.round(np.asarray(channels_by_samples).T * 32767).astype("<i2")
    with wave.open(str(path), "wb") as out:
        out.setnchannels(data.shape[1])
        out.setsampwidth(2)
        out.setframerate(rate)
        out.writeframes(data.tobytes())
    return path


def read_int16_wav(path):
    with wave.open(str(path), "rb") as f:
        params = (f.getnchannels(), f.getsampwidth(), f.getframerate())
        samples = np.frombuffer(f.readframes(f.getnframes()), dtype="<i2")
    return params, samples


# --- numpy reference of the log-Mel definition ----------------------------------------------

def slaney_hz_to_mel(hz):
    hz = np.asarray(hz, dtype=np.float64)
    return np.where(hz < 1000.0, hz * 3.0 / 200.0, 15.0 + np.log(np.maximum(hz, 1e-9) / 1000.0) / (np.log(6.4) / 27.0))


def slaney_mel_to_hz(mel):
    mel = np.asarray(mel, dtype=np.float64)
    return np.where(mel < 15.0, mel * 200.0 / 3.0, 1000.0 * np.exp((np.log(6.4) / 27.0) * (mel - 15.0)))


def slaney_filters():
    edges = slaney_mel_to_hz(np.linspace(0.0, slaney_hz_to_mel(8000.0), N_MELS + 2))
    freqs = np.arange(N_FFT // 2 + 1) * RATE / N_FFT
    lower, centre, upper = edges[:-2, None], edges[1:-1, None], edges[2:, None]
    rising = (freqs[None, :] - lower) / (centre - lower)
    falling = (upper - freqs[None, :]) / (upper - centre)
    return np.maximum(0.0, np.minimum(rising, falling)) * (2.0 / (upper - lower))


def numpy_log_mel(y):
    y = np.asarray(y, dtype=np.float64)
    padded = np.pad(y, N_FFT // 2, mode="reflect")
    frames = 1 + (len(padded) - N_FFT) // HOP
    window = 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(N_FFT) / N_FFT)  # periodic Hann
    stack = np.stack([padded[t * HOP:t * HOP + N_FFT] * window for t in range(frames)], axis=1)
    power = np.abs(np.fft.rfft(stack, axis=0)) ** 2
    mel = slaney_filters() @ power
    db = 10.0 * np.log10(np.maximum(mel, 1e-10)) - 10.0 * np.log10(max(mel.max(), 1e-10))
    return np.maximum(db, db.max() - 80.0)


def chirp(n):
    t = np.arange(n) / RATE
    duration = n / RATE
    return 0.7 * np.sin(2 * np.pi * (80 * t + 0.5 * (7000 - 80) / duration * t * t))


class LoadAudio(unittest.TestCase):
    def setUp(self):
        self.dir = scratch(self)

    def test_stereo_44k_wav_becomes_16k_mono_float32_with_the_tone_kept(self):
        n = 44100  # one second
        t = np.arange(n) / 44100
        tone = np.sin(2 * np.pi * 500 * t)
        path = write_int16_wav(self.dir / "stereo.wav", [0.6 * tone, 0.2 * tone], 44100)
        samples = gesturegen.load_audio(str(path))
        self.assertIsInstance(samples, np.ndarray)
        self.assertEqual(samples.dtype, np.float32)
        self.assertEqual(samples.shape, (16000,))
        spectrum = np.abs(np.fft.rfft(samples))
        self.assertAlmostEqual(np.argmax(spectrum) * RATE / len(samples), 500.0, delta=1.0)
        self.assertAlmostEqual(float(np.abs(samples[2000:14000]).max()), 0.4, delta=0.005)  # channel average

    def test_missing_file_raises_input_error_naming_it(self):
        path = self.dir / "absent.wav"
        with self.assertRaises(gesturegen.InputError) as caught:
            gesturegen.load_audio(str(path))
        self.assertIn(str(path), str(caught.exception))
        self.assertIsInstance(caught.exception, ValueError)

    def test_text_renamed_wav_raises_input_error_naming_it(self):
        path = self.dir / "words.wav"
        path.write_text("not audio at all\n")
        with self.assertRaises(gesturegen.InputError) as caught:
            gesturegen.load_audio(str(path))
        self.assertIn(str(path), str(caught.exception))

    def test_zero_frame_wav_raises_input_error_naming_it(self):
        path = write_int16_wav(self.dir / "empty.wav", np.zeros((1, 0)), 16000)
        with self.assertRaises(gesturegen.InputError) as caught:
            gesturegen.load_audio(str(path))
        self.assertIn(str(path), str(caught.exception))


    def test_a_wav_cut_short_of_its_header_loads_with_a_warning_saying_so(self):
        """The header's data chunk claims ~4 GB; the file holds 64 bytes (32 samples)."""
        path = self.dir / "cut.wav"
        write_int16_wav(path, [np.linspace(-0.5, 0.5, 32)], RATE)
        raw = bytearray(path.read_bytes())
        self.assertEqual(raw[36:40], b"data")
        raw[40:44] = (0xFFFFFFF0).to_bytes(4, "little")
        path.write_bytes(bytes(raw))
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            samples = gesturegen.load_audio(str(path))
        self.assertEqual(samples.shape, (32,))
        messages = [str(w.message) for w in caught if issubclass(w.category, UserWarning)]
        self.assertEqual(len(messages), 1, messages)
        self.assertIn("cut.wav: data: the header declares 134217.728 s", messages[0])
        self.assertIn("cut short", messages[0])


class LogMel(unittest.TestCase):
    def assert_matches_numpy(self, y):
        ours = gesturegen.log_mel(y)
        reference = numpy_log_mel(y)
        self.assertEqual(ours.shape, reference.shape)
        worst = float(np.abs(ours.astype(np.float64) - reference).max())
        self.assertLessEqual(worst, 0.05, f"worst difference {worst:.4f} dB")

    def test_chirp_matches_numpy_rfft_reference(self):
        self.assert_matches_numpy(chirp(24000).astype(np.float32))

    def test_seeded_noise_as_float64_matches_numpy_rfft_reference(self):
        rng = np.random.default_rng(20261214)
        self.assert_matches_numpy(rng.uniform(-0.5, 0.5, 13001))  # float64 in: accepted

    def test_signal_shorter_than_the_padding_matches_numpy_reflect(self):
        rng = np.random.default_rng(3)
        self.assert_matches_numpy(rng.normal(0, 0.1, 300).astype(np.float32))  # reflection wraps

    def test_shape_dtype_and_no_copy_of_the_result(self):
        out = gesturegen.log_mel(np.zeros(36267, dtype=np.float32) + chirp(36267).astype(np.float32))
        self.assertEqual(out.dtype, np.float32)
        self.assertEqual(out.shape, (128, 71))  # 1 + 36267 // 512; segments slice 70 (log_mel.h)
        self.assertTrue(out.flags["C_CONTIGUOUS"])
        self.assertFalse(out.flags["OWNDATA"])  # a view of the C++ buffer
        self.assertAlmostEqual(float(out.max()), 0.0, places=6)
        self.assertGreaterEqual(float(out.min()), -80.0)

    def test_bad_input_raises_input_error(self):
        with self.assertRaises(gesturegen.InputError):
            gesturegen.log_mel(np.zeros(0, dtype=np.float32))
        with self.assertRaises(gesturegen.InputError):
            gesturegen.log_mel(np.zeros((2, 1000), dtype=np.float32))
        with self.assertRaises(gesturegen.InputError) as caught:
            gesturegen.log_mel(np.array([0.0, math.nan, 0.1]))
        self.assertIn("samples[1]", str(caught.exception))


class Speak(unittest.TestCase):
    def test_returns_16k_samples_and_an_ordered_transcript(self):
        spoken = gesturegen.speak("the quick brown fox jumps over the lazy dog")
        self.assertEqual(set(spoken), {"samples", "sample_rate", "transcript"})
        self.assertEqual(spoken["sample_rate"], 16000)
        samples = spoken["samples"]
        self.assertEqual(samples.dtype, np.float32)
        self.assertEqual(samples.ndim, 1)
        duration = len(samples) / 16000
        words = spoken["transcript"]
        self.assertEqual([w["word"] for w in words],
                         ["the", "quick", "brown", "fox", "jumps", "over", "the", "lazy", "dog"])
        starts = [w["start"] for w in words]
        self.assertEqual(starts, sorted(set(starts)))
        for w in words:
            self.assertLess(w["start"], w["end"])
            self.assertLessEqual(w["end"], duration)

    def test_same_text_gives_identical_samples(self):
        a = gesturegen.speak("hello there", words_per_minute=200)
        b = gesturegen.speak("hello there", words_per_minute=200)
        np.testing.assert_array_equal(a["samples"], b["samples"])

    def test_bad_arguments_raise_input_error(self):
        with self.assertRaises(gesturegen.InputError):
            gesturegen.speak("")
        with self.assertRaises(gesturegen.InputError) as caught:
            gesturegen.speak("hello", voice="no-such-voice")
        self.assertIn("no-such-voice", str(caught.exception))
        with self.assertRaises(gesturegen.InputError):
            gesturegen.speak("hello", words_per_minute=5)


class WriteWav(unittest.TestCase):
    def setUp(self):
        self.dir = scratch(self)

    def test_writes_16_bit_mono_pcm_that_reads_back(self):
        path = self.dir / "out.wav"
        values = (0.8 * np.sin(np.arange(4000) * 0.03)).astype(np.float64)  # any float dtype
        gesturegen.write_wav(str(path), values)
        (channels, width, rate), ints = read_int16_wav(path)
        self.assertEqual((channels, width, rate), (1, 2, 16000))
        np.testing.assert_allclose(ints / 32768.0, values, atol=1.0 / 32768 + 1e-9)
        np.testing.assert_allclose(gesturegen.load_audio(str(path)), values, atol=1.0 / 32768 + 1e-6)

    def test_spoken_audio_round_trips_through_a_file(self):
        spoken = gesturegen.speak("one two")
        path = self.dir / "spoken.wav"
        gesturegen.write_wav(str(path), spoken["samples"], spoken["sample_rate"])
        back = gesturegen.load_audio(str(path))
        self.assertEqual(back.shape, spoken["samples"].shape)
        np.testing.assert_allclose(back, np.clip(spoken["samples"], -1, 1), atol=1.0 / 32768 + 1e-6)

    def test_nan_is_refused_and_the_old_file_kept(self):
        path = self.dir / "keep.wav"
        gesturegen.write_wav(str(path), np.full(100, 0.25, dtype=np.float32))
        before = path.read_bytes()
        bad = np.full(100, 0.25, dtype=np.float32)
        bad[7] = np.nan
        with self.assertRaises(gesturegen.InputError) as caught:
            gesturegen.write_wav(str(path), bad)
        self.assertIn(str(path), str(caught.exception))
        self.assertEqual(path.read_bytes(), before)


if __name__ == "__main__":
    unittest.main()
