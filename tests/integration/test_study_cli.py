"""gesturegen study prepare / questionnaire / analyze as a user runs them: the study folder gets a
key with every pair once; the questionnaire page, driven in headless Chromium (playwright-core),
plays every pair video from the study folder, and its exported answers analyse to the choices
made; fabricated answer files give known percentages and e_div agreement."""
import json
import pathlib
import shutil
import struct
import subprocess
import unittest

import numpy as np

from gesturegen_testing import SOURCE_DIR, run_cli, scratch, wobbling_dir_vecs, write_clip_json

NODE = shutil.which("node")
CHROMIUM = pathlib.Path("/usr/bin/chromium")
PLAYWRIGHT = SOURCE_DIR / "tools" / "node_modules" / "playwright-core" / "package.json"
DRIVER = SOURCE_DIR / "tests" / "tools" / "answer_questionnaire.js"


def write_wav(path, seconds=1.0, rate=16000):
    import wave
    t = np.arange(int(seconds * rate)) / rate
    samples = (0.2 * np.sin(2 * np.pi * 220 * t) * 32767).astype("<i2")
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(samples.tobytes())
    return path


def make_spec(folder, names, e_div=None, seed=7):
    write_wav(folder / "speech.wav")
    conditions = []
    for i, name in enumerate(names):
        write_clip_json(folder / f"{name}.clip.json", wobbling_dir_vecs(15, seed=i))
        entry = {"name": name, "clip": f"{name}.clip.json", "label": name.upper()}
        if e_div:
            entry["e_div"] = e_div[i]
        conditions.append(entry)
    spec = {"format": "gesturegen-study", "version": 1, "audio": "speech.wav", "conditions": conditions,
            "resolution": [160, 120], "seed": seed}
    path = folder / "s.study.json"
    path.write_text(json.dumps(spec))
    return path


def answers_document(key, preferred, rater="r"):
    """An answers file in screen terms (A = left) for preferred[(x, y)] = the chosen condition."""
    answers = []
    for pair in key["pairs"]:
        chosen = preferred[tuple(sorted((pair["left"], pair["right"])))]
        answers.append({"pair": pair["id"], "diversity": "A" if chosen == pair["left"] else "B",
                        "human_likeness": None, "smoothness": None})
    return {"format": "gesturegen-study-answers", "version": 1, "rater": rater, "answers": answers}


class StudyPrepare(unittest.TestCase):
    def test_prepare_writes_key_spec_and_page_and_keeps_the_key_on_rerun(self):
        folder = scratch(self)
        spec = make_spec(folder, ["a", "b", "c", "d"])
        out = folder / "study"
        run_cli("study", "prepare", "--study", spec, "--out", out)
        key = json.loads((out / "key.json").read_text())
        self.assertEqual(len(key["pairs"]), 6)
        self.assertEqual({tuple(sorted((p["left"], p["right"]))) for p in key["pairs"]},
                         {("a", "b"), ("a", "c"), ("a", "d"), ("b", "c"), ("b", "d"), ("c", "d")})
        page = (out / "questionnaire" / "index.html").read_text()
        for pair in key["pairs"]:
            self.assertIn(pair["video"], page)
        for name in ("\"a\"", "\"left\"", "\"right\""):
            self.assertNotIn(name, page)
        self.assertTrue(pathlib.Path(json.loads((out / "study.json").read_text())["audio"]).is_absolute())
        before = (out / "key.json").read_bytes()
        run_cli("study", "prepare", "--study", spec, "--out", out)
        self.assertEqual((out / "key.json").read_bytes(), before)
        # Another seed for the same folder would re-shuffle rendered pairs: refused.
        data = json.loads(spec.read_text()); data["seed"] = 8; spec.write_text(json.dumps(data))
        result = run_cli("study", "prepare", "--study", spec, "--out", out, check=False)
        self.assertEqual(result.returncode, 2)
        self.assertIn("key.json", result.stderr)

    def test_bad_spec_exits_2_naming_the_field(self):
        folder = scratch(self)
        spec = make_spec(folder, ["a", "b"])
        data = json.loads(spec.read_text()); data["resolution"] = [161, 120]; spec.write_text(json.dumps(data))
        result = run_cli("study", "prepare", "--study", spec, "--out", folder / "o", check=False)
        self.assertEqual(result.returncode, 2)
        self.assertIn("s.study.json: resolution", result.stderr)
        data["resolution"] = [160, 120]; data["conditions"][1]["clip"] = "nope.clip.json"; spec.write_text(json.dumps(data))
        result = run_cli("study", "prepare", "--study", spec, "--out", folder / "o", check=False)
        self.assertEqual(result.returncode, 2)
        self.assertIn("nope.clip.json", result.stderr)


class StudyStickman(unittest.TestCase):
    """The overlay frames render_study.py composites into condition videos."""

    def test_one_rgba_frame_per_video_frame_at_the_video_times_held_after_the_clip(self):
        folder = scratch(self)
        clip = write_clip_json(folder / "c.clip.json", wobbling_dir_vecs(10, seed=4, amplitude=0.8))  # 15 fps
        out = folder / "frames"
        run_cli("study", "stickman", "--clip", clip, "--out", out, "--size", 64, 50, "--fps", 30, "--frames", 25)
        frames = sorted(out.iterdir())
        self.assertEqual([f.name for f in frames], [f"frame_{k:05d}.png" for k in range(25)])
        header = frames[0].read_bytes()[:26]
        self.assertEqual(header[:8], b"\x89PNG\r\n\x1a\n")
        width, height, depth, colour = struct.unpack(">IIBB", header[16:26])
        self.assertEqual((width, height, depth, colour), (64, 50, 8, 6))  # 8-bit RGBA
        data = [f.read_bytes() for f in frames]
        # Video frame k is the clip at k / 30 s: even frames are clip frames, odd ones between.
        self.assertNotEqual(data[0], data[2])
        self.assertNotEqual(data[1], data[0])
        self.assertNotEqual(data[1], data[2])
        # The clip's last frame (9) is at 0.6 s = video frame 18; after it the pose is held.
        self.assertNotEqual(data[16], data[18])
        self.assertEqual(data[18], data[24])

    def test_bad_arguments_exit_2_naming_the_argument(self):
        folder = scratch(self)
        clip = write_clip_json(folder / "c.clip.json", wobbling_dir_vecs(10, seed=4))
        base = ["study", "stickman", "--clip", clip, "--out", folder / "f"]
        for extra, named in ((["--size", 4, 50, "--fps", 15, "--frames", 3], "--size"),
                             (["--size", 64, 50, "--fps", 0, "--frames", 3], "--fps"),
                             (["--size", 64, 50, "--fps", 15, "--frames", 0], "--frames")):
            result = run_cli(*base, *extra, check=False)
            self.assertEqual(result.returncode, 2, result.stderr)
            self.assertIn(named, result.stderr)
        result = run_cli("study", "stickman", "--clip", folder / "nope.clip.json", "--out", folder / "f",
                         "--size", 64, 50, "--fps", 15, "--frames", 3, check=False)
        self.assertEqual(result.returncode, 2)
        self.assertIn("nope.clip.json", result.stderr)
        self.assertFalse((folder / "f").exists() and any((folder / "f").iterdir()))


class StudyAnalyze(unittest.TestCase):
    def setUp(self):
        self.folder = scratch(self)
        spec = make_spec(self.folder, ["p", "q", "r"], e_div=[14.4, 9.0, 2.0], seed=3)
        self.study = self.folder / "study"
        run_cli("study", "prepare", "--study", spec, "--out", self.study)
        self.key = json.loads((self.study / "key.json").read_text())

    def test_fabricated_answers_give_the_known_percentages(self):
        answers = self.folder / "answers"
        answers.mkdir()
        # Five raters: p over q 4 of 5 (80 %), p over r 5 of 5, q over r 2 of 5 (40 %).
        pq = ["p", "p", "p", "p", "q"]
        pr = ["p"] * 5
        qr = ["q", "q", "r", "r", "r"]
        for i in range(5):
            doc = answers_document(self.key, {("p", "q"): pq[i], ("p", "r"): pr[i], ("q", "r"): qr[i]}, f"r{i}")
            (answers / f"rater{i}.json").write_text(json.dumps(doc))
        report = self.folder / "report"
        run_cli("study", "analyze", "--study", self.study, "--answers", answers, "--out", report)
        data = json.loads((report / "preferences.json").read_text())
        self.assertEqual(data["raters"], 5)
        rows = {(r["first"], r["second"]): r for r in data["questions"]["diversity"]}
        self.assertEqual(rows[("p", "q")]["first_count"], 4)
        self.assertAlmostEqual(rows[("p", "q")]["first_percent"], 80.0)
        self.assertAlmostEqual(rows[("p", "r")]["first_percent"], 100.0)
        self.assertAlmostEqual(rows[("q", "r")]["first_percent"], 40.0)
        self.assertAlmostEqual(rows[("q", "r")]["second_percent"], 60.0)
        # e_div order p > q > r: agreeing judgements 4 + 5 + 2 = 11 of 15.
        self.assertEqual(data["e_div_agreement"]["agree"], 11)
        self.assertEqual(data["e_div_agreement"]["total"], 15)
        markdown = (report / "preferences.md").read_text()
        self.assertIn("| P | Q | 80.0 % (4) | 20.0 % (1) |", markdown)
        svg = (report / "preference_chart.svg").read_text()
        self.assertTrue(svg.startswith("<svg"))
        self.assertEqual(svg.count('<g class="pair">'), 3)
        self.assertIn('data-percent="80.00"', svg)
        import xml.dom.minidom
        xml.dom.minidom.parseString(svg)  # well-formed
        png = (report / "preference_chart.png").read_bytes()
        self.assertEqual(png[:8], b"\x89PNG\r\n\x1a\n")

    def test_an_answer_file_with_an_unknown_pair_exits_2(self):
        answers = self.folder / "answers"
        answers.mkdir()
        doc = answers_document(self.key, {("p", "q"): "p", ("p", "r"): "p", ("q", "r"): "q"})
        doc["answers"][0]["pair"] = "pair_77"
        (answers / "x.json").write_text(json.dumps(doc))
        result = run_cli("study", "analyze", "--study", self.study, "--answers", answers,
                         "--out", self.folder / "report", check=False)
        self.assertEqual(result.returncode, 2)
        self.assertIn("x.json: answers[0].pair", result.stderr)


@unittest.skipUnless(NODE and CHROMIUM.exists() and PLAYWRIGHT.exists() and shutil.which("ffmpeg"),
                     "needs node, /usr/bin/chromium, tools/node_modules/playwright-core and ffmpeg (scripts/setup.sh)")
class QuestionnaireInChromium(unittest.TestCase):
    def test_a_rater_answers_every_pair_and_the_export_analyses_to_those_choices(self):
        folder = scratch(self)
        spec = make_spec(folder, ["p", "q", "r"], e_div=[3.0, 2.0, 1.0], seed=5)
        study = folder / "study"
        run_cli("study", "prepare", "--study", spec, "--out", study)
        key = json.loads((study / "key.json").read_text())
        (study / "pairs").mkdir()
        for pair in key["pairs"]:  # tiny placeholder H.264 videos, as the renderer writes them
            subprocess.run(["ffmpeg", "-v", "error", "-y", "-f", "lavfi", "-i", "testsrc=size=64x48:rate=10:duration=1",
                            "-c:v", "libx264", "-pix_fmt", "yuv420p", str(study / pair["video"])], check=True)
        # The rater prefers the first condition in spec order on every pair, except q over r.
        choices = {}
        for pair in key["pairs"]:
            wanted = min(pair["left"], pair["right"])
            if {pair["left"], pair["right"]} == {"q", "r"}:
                wanted = "r"
            choices[pair["id"]] = "A" if wanted == pair["left"] else "B"
        answers = folder / "answers"
        answers.mkdir()
        result = subprocess.run([NODE, str(DRIVER), "--page", str(study / "questionnaire" / "index.html"),
                                 "--out", str(answers / "alice.json"), "--rater", "alice",
                                 "--choices", json.dumps(choices), "--optional"],
                                capture_output=True, text=True, timeout=120)
        self.assertEqual(result.returncode, 0, result.stderr)
        seen = json.loads(result.stdout.strip().splitlines()[-1])
        self.assertEqual(sorted(seen["shown"]), sorted(p["id"] for p in key["pairs"]))
        self.assertEqual(seen["page_errors"], [])
        self.assertEqual(seen["video_errors"], [], "a pair video did not load from the study folder")
        self.assertTrue(all(seen["next_disabled_before_answer"]), "Next must wait for the diversity answer")
        self.assertEqual(seen["suggested_filename"], "answers_alice.json")
        exported = json.loads((answers / "alice.json").read_text())
        self.assertEqual(exported["format"], "gesturegen-study-answers")
        self.assertEqual(exported["rater"], "alice")
        self.assertEqual(exported["order"], seen["shown"])
        self.assertEqual({a["pair"]: a["diversity"] for a in exported["answers"]}, choices)
        self.assertTrue(all(a["human_likeness"] == "B" and a["smoothness"] == "same" for a in exported["answers"]))
        report = folder / "report"
        run_cli("study", "analyze", "--study", study, "--answers", answers, "--out", report)
        data = json.loads((report / "preferences.json").read_text())
        rows = {(r["first"], r["second"]): r for r in data["questions"]["diversity"]}
        self.assertEqual(rows[("p", "q")]["first_count"], 1)
        self.assertEqual(rows[("q", "r")]["second_count"], 1)
        self.assertEqual(data["e_div_agreement"]["agree"], 2)
        self.assertEqual(len(data["questions"]["smoothness"]), 3)


if __name__ == "__main__":
    unittest.main()


class StudyPlan(unittest.TestCase):
    """`study plan` generates one clip per model for the speech and writes a spec the study
    reader accepts, with the overlay and bone-map choices given on the command line."""

    def test_plan_generates_each_condition_and_writes_a_valid_spec(self):
        from test_generate_cli import DEMO_MODEL, has_generator
        if not DEMO_MODEL.exists() or not has_generator():
            self.skipTest("needs the generator and the bundled demo model")
        folder = scratch(self)
        speech = write_wav(folder / "speech.wav", seconds=2.5)
        spec_path = folder / "plan.study.json"
        run_cli("study", "plan", "--audio", speech, "--model", DEMO_MODEL, "--model", DEMO_MODEL,
                "--name", "first", "--name", "second", "--out", spec_path, "--stickman", "--bonemap", "auto",
                "--resolution", "320", "240", "--seed", "3")
        spec = json.loads(spec_path.read_text())
        self.assertTrue(spec["stickman"])
        self.assertEqual(spec["bonemap"], "auto")
        self.assertEqual(spec["resolution"], [320, 240])
        self.assertEqual([c["name"] for c in spec["conditions"]], ["first", "second"])
        clips = [json.loads((spec_path.parent / c["clip"]).read_text()) for c in spec["conditions"]]
        # 2.5 s of speech at 15 fps; one model twice gives one clip twice (generation is deterministic).
        self.assertEqual(len(clips[0]["dir_vecs"]), 38)
        self.assertEqual(clips[0]["dir_vecs"], clips[1]["dir_vecs"])
        # The study reader takes the spec as it is.
        run_cli("study", "prepare", "--study", spec_path, "--out", folder / "study")
        self.assertEqual(len(json.loads((folder / "study" / "key.json").read_text())["pairs"]), 1)
