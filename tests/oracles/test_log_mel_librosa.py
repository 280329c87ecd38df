"""The log-Mel front end (gesturegen.log_mel, core/audio/log_mel.cpp) against librosa itself, the
library the TED dataset's features were made with (tools/requirements/oracles.txt pins the
version). DESIGN §8's parameters: melspectrogram(sr=16000, n_fft=1024, hop_length=512,
n_mels=128, power=2) with a Hann window, centred frames with reflect padding and Slaney mel
filters 0-8 kHz, then power_to_db(ref=np.max) with its 80 dB floor.

What differs between librosa versions: 0.10.0 changed the centred STFT's default padding from
"reflect" (0.7-0.9, what the TED features used) to "constant" (zeros), so with librosa >= 0.10
pad_mode="reflect" must be passed to reproduce them; the test shows the default then differs
only in the frames the padding reaches. Run with the oracles venv's Python (ctest oracles.*)."""
import inspect
import math
import os
import sys
import unittest

import librosa
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "integration"))
from gesturegen_testing import BUILD_DIR  # noqa: E402

sys.path.insert(0, str(BUILD_DIR / "python"))
import gesturegen  # noqa: E402

RATE, N_FFT, HOP, MELS = 16000, 1024, 512, 128
TOLERANCE_DB = 0.01


def librosa_log_mel(samples, pad_mode="reflect"):
    power = librosa.feature.melspectrogram(y=samples, sr=RATE, n_fft=N_FFT, hop_length=HOP, n_mels=MELS,
                                           power=2.0, window="hann", center=True, pad_mode=pad_mode,
                                           htk=False, norm="slaney", fmin=0.0, fmax=RATE / 2)
    return librosa.power_to_db(power, ref=np.max, top_db=80.0)


def chirp(n):
    t = np.arange(n) / RATE
    return (0.8 * np.sin(2 * math.pi * (60 * t + 0.5 * (7500 - 60) / (n / RATE) * t * t))).astype(np.float32)


def tone_mix(n):
    t = np.arange(n) / RATE
    return (0.5 * np.sin(2 * math.pi * 220 * t) + 0.25 * np.sin(2 * math.pi * 1000 * t + 0.3)
            + 0.1 * np.sin(2 * math.pi * 3150 * t + 1.1)).astype(np.float32)


def noise(n, seed):
    return np.random.default_rng(seed).uniform(-0.5, 0.5, n).astype(np.float32)


class LogMelMatchesLibrosa(unittest.TestCase):
    def compare(self, name, samples):
        ours = gesturegen.log_mel(samples)
        reference = librosa_log_mel(samples)
        self.assertEqual(ours.shape, reference.shape, name)
        worst = float(np.max(np.abs(ours - reference)))
        print(f"librosa {librosa.__version__} vs gesturegen.log_mel, {name} ({len(samples)} samples, "
              f"{ours.shape[1]} frames): worst |difference| {worst:.5f} dB")
        self.assertLess(worst, TOLERANCE_DB, name)
        return ours

    def test_chirp(self):
        self.compare("chirp 60 Hz-7.5 kHz", chirp(20000))

    def test_tone_mix(self):
        self.compare("tone mix", tone_mix(16001))

    def test_seeded_noise(self):
        self.compare("uniform noise", noise(9000, 1234))

    def test_spoken_sentence(self):
        spoken = gesturegen.speak("The quick brown fox jumps over the lazy dog, twice.")
        self.assertEqual(spoken["sample_rate"], RATE)
        self.compare("espeak-ng sentence", np.asarray(spoken["samples"], dtype=np.float32))

    def test_one_segment_of_audio(self):
        self.assertEqual(self.compare("one 34-frame segment", noise(36267, 7)).shape, (128, 71))

    def test_librosa_default_padding_differs_only_where_the_padding_reaches(self):
        # Since librosa 0.10 the default is zero padding; frame t covers samples
        # [512 t - 512, 512 t + 512), so only the first frame and the last one or two see padding.
        default_padding = inspect.signature(librosa.stft).parameters["pad_mode"].default
        self.assertEqual(default_padding, "constant")
        samples = tone_mix(16001)
        ours = gesturegen.log_mel(samples)
        default = librosa_log_mel(samples, pad_mode=default_padding)
        per_frame = np.max(np.abs(ours - default), axis=0)
        print(f"librosa {librosa.__version__} with zero padding (its default since 0.10): worst difference "
              f"per frame {np.round(per_frame[:3], 2).tolist()} ... {np.round(per_frame[-3:], 2).tolist()} dB")
        self.assertGreater(per_frame[0], 1.0)
        self.assertLess(float(np.max(per_frame[1:-2])), TOLERANCE_DB)


if __name__ == "__main__":
    unittest.main(verbosity=2)
