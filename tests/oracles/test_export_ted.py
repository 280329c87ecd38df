"""scripts/export_ted.py run for real: a small LMDB written here in the TED Gesture dataset's
layout with the `lmdb` and `pyarrow` packages (keys '0000000000', ...; each value a
pyarrow-serialised dict {"vid", "clips": [{"words": [[word, start_s, end_s]] in seconds of the
video, "skeletons_3d": frames × 10 × 3 at 15 fps, "audio_raw": 16 kHz float samples, "start_time",
"end_time", ...}]}), exported, checked against values computed here from the same skeletons and
audio, and built into a dataset with `gesturegen dataset build --format ted-export`.
Run with the oracles venv's Python (ctest oracles.*)."""
import json
import math
import os
import pathlib
import subprocess
import sys
import unittest
import warnings
import wave

import lmdb
import numpy as np
import pyarrow

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "integration"))
from gesturegen_testing import MEAN_DIR_VEC, SOURCE_DIR, run_cli, scratch  # noqa: E402

FPS, RATE = 15, 16000
# DESIGN §4: ted10 bones (parent, child, mean length).
BONES = [(0, 1, 0.26), (1, 2, 0.18), (2, 3, 0.14), (1, 4, 0.22), (4, 5, 0.36), (5, 6, 0.33),
         (1, 7, 0.22), (7, 8, 0.36), (8, 9, 0.33)]


def skeleton_sequence(frames, seed):
    """Joint positions (frames, 10, 3), dataset frame: the mean pose with the forearms swinging."""
    rng = np.random.default_rng(seed)
    mean = MEAN_DIR_VEC / np.linalg.norm(MEAN_DIR_VEC, axis=1, keepdims=True)
    t = np.arange(frames) / FPS
    joints = np.zeros((frames, 10, 3))
    for f in range(frames):
        for b, (parent, child, length) in enumerate(BONES):
            direction = mean[b].copy()
            if b in (4, 5, 7, 8):  # upper arms and forearms swing
                direction += 0.6 * np.array([np.sin(2 * math.pi * 0.7 * t[f] + b), np.cos(2 * math.pi * 0.9 * t[f] + b), 0.3])
            direction /= np.linalg.norm(direction)
            joints[f, child] = joints[f, parent] + length * direction
    return joints + rng.normal(0, 1e-3, size=(1, 10, 3)) + np.array([0.1, -0.5, 2.0])  # anywhere in space


def clip_dict(frames, seed, start_time):
    seconds = frames / FPS
    rng = np.random.default_rng(seed)
    audio = (0.3 * np.sin(2 * math.pi * 180 * np.arange(int(seconds * RATE)) / RATE)
             + 0.05 * rng.standard_normal(int(seconds * RATE))).astype(np.float32)
    words = [[f"word{i}", start_time + 0.35 * i, start_time + 0.35 * i + 0.3] for i in range(int(seconds / 0.35))]
    return {"words": words, "skeletons_3d": skeleton_sequence(frames, seed), "audio_raw": audio,
            "start_time": start_time, "end_time": start_time + seconds,
            "start_frame_no": int(start_time * FPS), "end_frame_no": int(start_time * FPS) + frames,
            "skeletons": np.zeros((frames, 8, 2)), "audio_feat": np.zeros((frames, 32))}


def write_ted_lmdb(folder, videos):
    env = lmdb.open(str(folder), map_size=1 << 28)
    with env.begin(write=True) as txn, warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)  # pyarrow.serialize is deprecated, still the format
        for i, video in enumerate(videos):
            txn.put(f"{i:010}".encode("ascii"), pyarrow.serialize(video).to_buffer().to_pybytes())
    env.close()


class ExportTed(unittest.TestCase):
    def test_export_and_build_a_dataset(self):
        work = scratch(self)
        videos = [
            {"vid": "abcdefghijk", "clips": [clip_dict(64, 1, 12.0), clip_dict(50, 2, 40.5)]},
            {"vid": "lmnopqrstuv", "clips": [clip_dict(80, 3, 3.25)]},
        ]
        broken = clip_dict(40, 4, 0.0)
        broken["skeletons_3d"][5, 5] = broken["skeletons_3d"][5, 4]  # a zero-length forearm
        videos[1]["clips"].append(broken)
        write_ted_lmdb(work / "lmdb_train", videos)

        out = work / "export"
        result = subprocess.run([sys.executable, str(SOURCE_DIR / "scripts" / "export_ted.py"),
                                 str(work / "lmdb_train"), str(out)], capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertIn("exported 3 clips", result.stdout)
        self.assertIn("1 skipped", result.stdout)

        index = json.loads((out / "ted_export.json").read_text())
        self.assertEqual(index["format"], "gesturegen-ted-export")
        self.assertEqual([c["name"] for c in index["clips"]], ["abcdefghijk_000", "abcdefghijk_001", "lmnopqrstuv_000"])
        sources = {"abcdefghijk_000": videos[0]["clips"][0], "abcdefghijk_001": videos[0]["clips"][1],
                   "lmnopqrstuv_000": videos[1]["clips"][0]}
        for name, source in sources.items():
            clip = json.loads((out / f"{name}.clip.json").read_text())
            joints = source["skeletons_3d"]
            expected = np.stack([(joints[:, c] - joints[:, p]) / np.linalg.norm(joints[:, c] - joints[:, p], axis=1)[:, None]
                                 for p, c, _ in BONES], axis=1)
            np.testing.assert_allclose(np.array(clip["dir_vecs"]), expected, atol=2e-6)
            self.assertEqual((clip["fps"], clip["frame"], clip["skeleton"]), (15, "dataset", "ted10"))
            words = json.loads((out / f"{name}.json").read_text())
            self.assertEqual(len(words), len(source["words"]))
            self.assertAlmostEqual(words[2]["start"], source["words"][2][1] - source["start_time"], places=9)
            with wave.open(str(out / f"{name}.wav")) as speech:
                self.assertEqual((speech.getframerate(), speech.getnchannels(), speech.getsampwidth()), (RATE, 1, 2))
                pcm = np.frombuffer(speech.readframes(speech.getnframes()), dtype="<i2")
            np.testing.assert_allclose(pcm / 32767.0, source["audio_raw"], atol=1 / 32767.0)

        dataset = work / "dataset"
        run_cli("dataset", "build", "--source", out, "--out", dataset, "--format", "ted-export",
                "--val", "0.34", "--test", "0.34")
        manifest = json.loads((dataset / "manifest.json").read_text())
        self.assertEqual(manifest["source"]["format"], "ted-export")
        self.assertEqual(sorted(manifest["speakers"]), ["abcdefghijk", "lmnopqrstuv"])
        segments = sum((n - 34) // 10 + 1 for n in (64, 50, 80))  # DESIGN §4: 34 frames, stride 10
        self.assertEqual(manifest["filters"]["segments"], segments)
        self.assertEqual(manifest["filters"]["kept"], segments)  # moving arms, a word every 0.35 s
        info = run_cli("dataset", "info", dataset).stdout
        print(info)


if __name__ == "__main__":
    unittest.main(verbosity=2)
