"""gesturegen study render, end to end in headless Blender: a two-condition, 2-second, 160×120
study renders; every video has H.264 video and AAC audio of the speech's length (ffprobe); the
two conditions' frames differ; the pair count and key are right; a re-run skips what is done.
Slow (a few minutes on 2 cores): skipped unless blender, ffmpeg and the default rig are there."""
import json
import pathlib
import shutil
import subprocess
import unittest

import numpy as np

from gesturegen_testing import SOURCE_DIR, run_cli, scratch, wobbling_dir_vecs, write_clip_json
from test_study_cli import write_wav

RIG = SOURCE_DIR / "assets" / "rigs" / "default.glb"


def probe(path):
    out = subprocess.run(["ffprobe", "-v", "error", "-show_entries",
                          "stream=codec_type,codec_name,width,height,duration", "-of", "json", str(path)],
                         capture_output=True, text=True, check=True).stdout
    return {s["codec_type"]: s for s in json.loads(out)["streams"]}


def frame_at(path, seconds, width, height):
    raw = subprocess.run(["ffmpeg", "-v", "error", "-ss", str(seconds), "-i", str(path), "-frames:v", "1",
                          "-f", "rawvideo", "-pix_fmt", "gray", "-"], capture_output=True, check=True).stdout
    return np.frombuffer(raw, dtype=np.uint8).reshape(height, width).astype(np.float64)


@unittest.skipUnless(shutil.which("blender") and shutil.which("ffmpeg") and RIG.exists(),
                     "needs blender, ffmpeg and assets/rigs/default.glb")
class StudyRender(unittest.TestCase):
    def test_two_condition_study_renders_videos_of_the_speech_length(self):
        folder = scratch(self)
        write_wav(folder / "speech.wav", seconds=2.0)
        # Two very different gesture clips: one still at the mean pose-ish, one moving a lot.
        write_clip_json(folder / "calm.clip.json", wobbling_dir_vecs(30, seed=1, amplitude=0.05))
        write_clip_json(folder / "lively.clip.json", wobbling_dir_vecs(30, seed=2, amplitude=0.9))
        spec = {"format": "gesturegen-study", "version": 1, "audio": "speech.wav",
                "conditions": [{"name": "calm", "clip": "calm.clip.json"},
                               {"name": "lively", "clip": "lively.clip.json"}],
                "resolution": [160, 120], "engine": "BLENDER_WORKBENCH", "fps": 15, "seed": 1}
        (folder / "s.study.json").write_text(json.dumps(spec))
        out = folder / "study"
        result = run_cli("study", "render", "--study", folder / "s.study.json", "--out", out)
        self.assertIn("TIMING", result.stdout)
        key = json.loads((out / "key.json").read_text())
        self.assertEqual(len(key["pairs"]), 1)
        self.assertEqual({key["pairs"][0]["left"], key["pairs"][0]["right"]}, {"calm", "lively"})
        videos = [(out / "conditions" / "calm.mp4", 160), (out / "conditions" / "lively.mp4", 160),
                  (out / key["pairs"][0]["video"], 320)]
        for path, width in videos:
            streams = probe(path)
            self.assertEqual(streams["video"]["codec_name"], "h264", path)
            self.assertEqual(streams["audio"]["codec_name"], "aac", path)
            self.assertEqual((streams["video"]["width"], streams["video"]["height"]), (width, 120))
            self.assertAlmostEqual(float(streams["video"]["duration"]), 2.0, delta=0.12)
            self.assertAlmostEqual(float(streams["audio"]["duration"]), 2.0, delta=0.12)
        calm = frame_at(out / "conditions" / "calm.mp4", 1.0, 160, 120)
        lively = frame_at(out / "conditions" / "lively.mp4", 1.0, 160, 120)
        self.assertGreater(np.abs(calm - lively).mean(), 1.0, "the two conditions render the same frames")
        self.assertGreater(calm.std(), 5.0, "the frame is blank")
        self.assertTrue((out / "questionnaire" / "index.html").exists())
        # A re-run skips every complete video.
        again = run_cli("study", "render", "--study", folder / "s.study.json", "--out", out)
        self.assertEqual(again.stdout.count("complete, skipped"), 3, again.stdout)


if __name__ == "__main__":
    unittest.main()
