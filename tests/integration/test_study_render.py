"""gesturegen study render, end to end in headless Blender, on a two-condition, 2-second, 160×120
study rendered twice, without and with the stick-figure overlay:
  - every video has H.264 video and AAC audio of the speech's length (ffprobe); the two
    conditions' frames differ; the pair count and key are right; a re-run skips what is done,
    and a re-run with the overlay switched renders the videos again;
  - with "stickman": true, the overlay corner of a frame differs from the same frame without it,
    the rest of the frame does not, and the corner changes as the clip moves;
  - frame-synchronous: the corner of video frame k is frame k of `gesturegen study stickman`
    composited onto the frame without the overlay, better than frames k±1, k±2 or k±6 are.
The camera's framing is checked in tests/blender/test_study_camera.py.
Slow (a few minutes on 2 cores): skipped unless blender, ffmpeg and the default rig are there."""
import json
import pathlib
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

from gesturegen_testing import HOSTILE_NAME, SOURCE_DIR, run_cli, scratch, wobbling_dir_vecs, write_clip_json
from test_study_cli import write_wav

RIG = SOURCE_DIR / "assets" / "rigs" / "default.glb"
WIDTH, HEIGHT, SECONDS, FPS = 160, 120, 2.0, 15
# The overlay box docs/user_study.md gives: top-left, a margin of 2 % of the height (2 px),
# 38 % of the height tall rounded to even (46 px), 1.25 × that wide rounded to even (58 px).
BOX_X, BOX_Y, BOX_W, BOX_H = 2, 2, 58, 46


def probe(path):
    out = subprocess.run(["ffprobe", "-v", "error", "-show_entries",
                          "stream=codec_type,codec_name,width,height,duration", "-of", "json", str(path)],
                         capture_output=True, text=True, check=True).stdout
    return {s["codec_type"]: s for s in json.loads(out)["streams"]}


def frame_at(path, seconds, width, height):
    raw = subprocess.run(["ffmpeg", "-v", "error", "-ss", str(seconds), "-i", str(path), "-frames:v", "1",
                          "-f", "rawvideo", "-pix_fmt", "gray", "-"], capture_output=True, check=True).stdout
    return np.frombuffer(raw, dtype=np.uint8).reshape(height, width).astype(np.float64)


def frame_number(path, k, width=WIDTH, height=HEIGHT):
    """Video frame k (counted from 0, decoded exactly, not sought by time) as luma floats: luma
    is kept at full resolution by H.264 4:2:0, colour is not."""
    raw = subprocess.run(["ffmpeg", "-v", "error", "-i", str(path), "-vf", f"select=eq(n\\,{k})", "-vsync", "0",
                          "-frames:v", "1", "-f", "rawvideo", "-pix_fmt", "gray", "-"],
                         capture_output=True, check=True).stdout
    return np.frombuffer(raw, dtype=np.uint8).reshape(height, width).astype(np.float64)


def png_luma_alpha(path):
    """An overlay PNG's luma (the same conversion as the video's) and alpha in [0, 1]."""
    def decode(pix_fmt, channels):
        # One file, not a pattern: the folder's name holds a '%d' (HOSTILE_NAME).
        raw = subprocess.run(["ffmpeg", "-v", "error", "-f", "image2", "-pattern_type", "none", "-i", str(path),
                              "-f", "rawvideo", "-pix_fmt", pix_fmt, "-"],
                             capture_output=True, check=True).stdout
        return np.frombuffer(raw, dtype=np.uint8).reshape(BOX_H, BOX_W, channels).astype(np.float64)
    return decode("gray", 1)[..., 0], decode("rgba", 4)[..., 3] / 255.0


def box(image):
    return image[BOX_Y:BOX_Y + BOX_H, BOX_X:BOX_X + BOX_W]


def write_study(folder, stickman):
    spec = {"format": "gesturegen-study", "version": 1, "audio": "speech.wav",
            "conditions": [{"name": "calm", "clip": "calm.clip.json"},
                           {"name": "lively", "clip": "lively.clip.json"}],
            "resolution": [WIDTH, HEIGHT], "engine": "BLENDER_WORKBENCH", "fps": FPS, "seed": 1,
            "stickman": stickman}
    path = folder / ("with_stickman.study.json" if stickman else "plain.study.json")
    path.write_text(json.dumps(spec))
    return path


@unittest.skipUnless(shutil.which("blender") and shutil.which("ffmpeg") and RIG.exists(),
                     "needs blender, ffmpeg and assets/rigs/default.glb")
class StudyRender(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        temporary = tempfile.TemporaryDirectory(prefix="gesturegen-it-study-")
        cls.addClassCleanup(temporary.cleanup)
        # The whole study lives under a folder whose name breaks shell lines and format strings
        # (HOSTILE_NAME): Blender, ffmpeg and gesturegen are started from argument vectors.
        cls.folder = pathlib.Path(temporary.name) / HOSTILE_NAME
        cls.folder.mkdir()
        write_wav(cls.folder / "speech.wav", seconds=SECONDS)
        frames = int(SECONDS * FPS)
        # Two very different gesture clips: one nearly still near the mean pose, one moving a lot.
        write_clip_json(cls.folder / "calm.clip.json", wobbling_dir_vecs(frames, seed=1, amplitude=0.05))
        write_clip_json(cls.folder / "lively.clip.json", wobbling_dir_vecs(frames, seed=2, amplitude=0.9))
        cls.plain_spec, cls.stickman_spec = write_study(cls.folder, False), write_study(cls.folder, True)
        cls.plain, cls.stickman = cls.folder / "plain", cls.folder / "stickman"
        cls.plain_run = run_cli("study", "render", "--study", cls.plain_spec, "--out", cls.plain)
        cls.stickman_run = run_cli("study", "render", "--study", cls.stickman_spec, "--out", cls.stickman)

    def test_two_condition_study_renders_videos_of_the_speech_length(self):
        out = self.plain
        self.assertIn("TIMING", self.plain_run.stdout)
        key = json.loads((out / "key.json").read_text())
        self.assertEqual(len(key["pairs"]), 1)
        self.assertEqual({key["pairs"][0]["left"], key["pairs"][0]["right"]}, {"calm", "lively"})
        for folder in (self.plain, self.stickman):
            videos = [(folder / "conditions" / "calm.mp4", WIDTH), (folder / "conditions" / "lively.mp4", WIDTH),
                      (folder / key["pairs"][0]["video"], 2 * WIDTH)]
            for path, width in videos:
                streams = probe(path)
                self.assertEqual(streams["video"]["codec_name"], "h264", path)
                self.assertEqual(streams["audio"]["codec_name"], "aac", path)
                self.assertEqual((streams["video"]["width"], streams["video"]["height"]), (width, HEIGHT))
                self.assertAlmostEqual(float(streams["video"]["duration"]), SECONDS, delta=0.12)
                self.assertAlmostEqual(float(streams["audio"]["duration"]), SECONDS, delta=0.12)
        calm = frame_at(out / "conditions" / "calm.mp4", 1.0, WIDTH, HEIGHT)
        lively = frame_at(out / "conditions" / "lively.mp4", 1.0, WIDTH, HEIGHT)
        self.assertGreater(np.abs(calm - lively).mean(), 1.0, "the two conditions render the same frames")
        self.assertGreater(calm.std(), 5.0, "the frame is blank")
        self.assertTrue((out / "questionnaire" / "index.html").exists())
        self.assertNotIn("ignored", self.stickman_run.stdout + self.stickman_run.stderr)

    def test_a_study_under_a_hostile_folder_name_renders_and_runs_no_command(self):
        self.assertEqual(self.folder.name, HOSTILE_NAME)
        self.assertTrue((self.stickman / "conditions" / "lively.mp4").exists())
        key = json.loads((self.plain / "key.json").read_text())
        self.assertTrue((self.plain / key["pairs"][0]["video"]).exists())
        for folder in (self.folder, self.folder.parent, self.plain, self.stickman, pathlib.Path.cwd()):
            self.assertFalse((folder / "pwned").exists(), f"a command ran in {folder}")

    def test_the_overlay_is_in_its_corner_only_and_moves_with_the_clip(self):
        for name in ("calm", "lively"):
            plain = frame_number(self.plain / "conditions" / f"{name}.mp4", 15)
            with_overlay = frame_number(self.stickman / "conditions" / f"{name}.mp4", 15)
            difference = np.abs(plain - with_overlay)
            inside = box(difference)
            outside = difference.copy()
            outside[:BOX_Y + BOX_H + 2, :BOX_X + BOX_W + 2] = np.nan  # the box and its chroma-blurred edge
            self.assertGreater(inside.mean(), 15.0, f"{name}: no overlay in the corner")
            # Outside, only the encoders differ (≈ 2 levels), not the picture.
            self.assertLess(np.nanmean(outside), 4.0, f"{name}: the overlay changed the rest of the frame")
        video = self.stickman / "conditions" / "lively.mp4"
        early, late = box(frame_number(video, 3)), box(frame_number(video, 20))
        plain = self.plain / "conditions" / "lively.mp4"
        plain_change = np.abs(box(frame_number(plain, 3)) - box(frame_number(plain, 20))).mean()
        self.assertGreater(np.abs(early - late).mean(), plain_change + 1.0, "the stick figure does not move")

    def test_the_overlay_shows_the_clips_pose_of_the_same_frame(self):
        frames_dir = self.folder / "expected_stickman"
        run_cli("study", "stickman", "--clip", self.folder / "lively.clip.json", "--out", frames_dir,
                "--size", BOX_W, BOX_H, "--fps", FPS, "--frames", int(SECONDS * FPS))
        plain = self.plain / "conditions" / "lively.mp4"
        video = self.stickman / "conditions" / "lively.mp4"
        for k in (8, 15, 22):
            underneath = box(frame_number(plain, k))
            shown = box(frame_number(video, k))

            def error(j):
                luma, alpha = png_luma_alpha(frames_dir / f"frame_{j:05d}.png")
                expected = alpha * luma + (1 - alpha) * underneath  # "over", in luma (affine in R'G'B')
                strokes = alpha > 0.9  # where the figure is drawn (the panel is 0.6)
                return np.abs(expected - shown)[strokes].mean()

            errors = {j: error(j) for j in (k - 6, k - 2, k - 1, k, k + 1, k + 2, k + 6)}
            others = min(e for j, e in errors.items() if j != k)
            self.assertLess(errors[k], 0.4 * others, f"frame {k}: {errors}")
            self.assertLess(errors[k], 10.0, f"frame {k}: {errors}")  # luma levels (measured ≈ 3–4)

    def test_a_rerun_skips_finished_videos_and_redoes_them_when_the_overlay_changes(self):
        again = run_cli("study", "render", "--study", self.stickman_spec, "--out", self.stickman)
        self.assertEqual(again.stdout.count("complete, skipped"), 3, again.stdout)
        folder = scratch(self)
        shutil.copytree(self.plain, folder / "plain")
        switched = json.loads(self.plain_spec.read_text())
        switched["stickman"] = True
        for name in ("speech.wav", "calm.clip.json", "lively.clip.json"):
            shutil.copy(self.folder / name, folder / name)
        (folder / "s.study.json").write_text(json.dumps(switched))
        redone = run_cli("study", "render", "--study", folder / "s.study.json", "--out", folder / "plain")
        self.assertEqual(redone.stdout.count("complete, skipped"), 0, redone.stdout)
        self.assertEqual(redone.stdout.count("TIMING condition"), 2, redone.stdout)


if __name__ == "__main__":
    unittest.main()
