"""The gesture dictionary (docs/dictionary.md) as a user meets it: `gesturegen dictionary
add/list/show/remove` on a BVH and a clip, the file checked against its schema; `generate
--dictionary` plays an entry where its phrase is said (the arms are the entry's from its stroke to
its end, and away from it the motion is the generation's own), a similar word plays it and an
unrelated one does not (with MiniLM weights), an entry never said is reported, a bad dictionary
is refused before anything is written; the Python module does the same on an in-memory object.
The optional tier adds real motion capture (../shared/data/bvh) and checks the same figures."""
import json
import unittest

import jsonschema
import numpy as np

import gesturegen
from gesturegen_testing import SHARED_DATA, SOURCE_DIR, run_cli, scratch, wobbling_dir_vecs, write_clip_json
from test_data_cli import BONEMAP, BVH, bvh_frame
from test_generate_cli import DEMO_MODEL, has_generator
from test_text_python import minilm_installed

ARMS = [4, 5, 7, 8]
BLEND_FRAMES = 5  # kDictionaryBlendFrames: the ramp into and out of an entry


def angles_deg(a, b):
    """Per-frame, per-bone angle between two arrays of unit vectors (..., 3)."""
    cross = np.linalg.norm(np.cross(a, b), axis=-1)
    return np.degrees(np.arctan2(cross, np.sum(a * b, axis=-1)))


def played_figures(clip, plain, dictionary):
    """For each played entry, the mean angle of the four arm bones to the entry from its stroke
    frame to its last frame; and the mean arm change against `plain` over frames more than 0.5 s
    from every entry's frames (the ramps included)."""
    gen, plain = np.asarray(clip["dir_vecs"]), np.asarray(plain["dir_vecs"])
    followed, near = [], np.zeros(len(gen), bool)
    for p in clip["provenance"]["gesture_dictionary"]["played"]:
        entry = np.asarray(dictionary["entries"][p["entry"]]["dir_vecs"])
        first = p["stroke_frame"] - dictionary["entries"][p["entry"]]["stroke"]
        frames = np.arange(p["stroke_frame"], p["frames"][1])
        bones = {"both": ARMS, "left": [4, 5], "right": [7, 8]}[p["arms"]]
        followed.append(angles_deg(gen[frames][:, bones], entry[frames - first][:, bones]).mean())
        near[max(0, p["frames"][0] - 8):p["frames"][1] + 8] = True
    away = angles_deg(gen[~near][:, ARMS], plain[~near][:, ARMS]).mean() if (~near).any() else 0.0
    return followed, away, int((~near).sum())


def schema_validator():
    schema = json.loads((SOURCE_DIR / "assets_schema" / "dict.schema.json").read_text())
    return jsonschema.Draft202012Validator(schema)


class DictionaryFiles(unittest.TestCase):
    """The file and its commands need no model."""

    def setUp(self):
        self.dir = scratch(self)
        self.bvh = self.dir / "take.bvh"
        self.bvh.write_text(BVH + "".join(bvh_frame(i) + "\n" for i in range(31)))
        self.bonemap = self.dir / "map.json"
        self.bonemap.write_text(json.dumps(BONEMAP))
        self.clip = write_clip_json(self.dir / "wave.clip.json", wobbling_dir_vecs(30, seed=3, amplitude=0.5))
        self.dict = self.dir / "my.dict.json"

    def test_add_list_show_remove_and_the_file_validates(self):
        added = run_cli("dictionary", "add", "--phrase", "Enormous", "--motion", self.bvh, "--frames", "4:28",
                        "--stroke", "16", "--bonemap", self.bonemap, "--out", self.dict)
        self.assertIn("entry 0", added.stdout)
        run_cli("dictionary", "add", "--phrase", "over there", "--motion", self.clip, "--frames", "5:20",
                "--hand", "either", "--strength", "0.5", "--offset", "-2", "--threshold", "0.8", "--out", self.dict)
        document = json.loads(self.dict.read_text())
        schema_validator().validate(document)
        first, second = document["entries"]
        # BVH frames 4:28 at 30 fps are 15-fps frames 2 to 13; the stroke, BVH frame 16, is frame 8.
        self.assertEqual(len(first["dir_vecs"]), 12)
        self.assertEqual(first["stroke"], 8 - 2)
        self.assertEqual(first["source"]["kind"], "bvh")
        self.assertEqual(first["source"]["frames"], [4, 28])
        self.assertEqual(len(second["dir_vecs"]), 15)
        clip_vectors = np.asarray(json.loads(self.clip.read_text())["dir_vecs"])[5:20]
        np.testing.assert_allclose(second["dir_vecs"], clip_vectors, atol=1e-6)
        self.assertEqual((second["hand"], second["strength"], second["offset"]), ("either", 0.5, -2))
        self.assertAlmostEqual(second["threshold"], 0.8, places=6)

        listed = run_cli("dictionary", "list", self.dict).stdout.splitlines()
        self.assertEqual(len(listed), 2)
        self.assertIn('"Enormous": 12 frames', listed[0])
        shown = run_cli("dictionary", "show", self.dict, "1").stdout
        self.assertIn("its motion's own arm:", shown)
        self.assertIn("wave.clip.json", shown)
        run_cli("dictionary", "remove", self.dict, "0")
        left = json.loads(self.dict.read_text())["entries"]
        self.assertEqual([e["phrase"] for e in left], ["over there"])
        missing = run_cli("dictionary", "remove", self.dict, "3", check=False)
        self.assertEqual(missing.returncode, 2)
        self.assertIn("entries[3]", missing.stderr)

    def test_a_refused_entry_leaves_the_file_as_it_was(self):
        run_cli("dictionary", "add", "--phrase", "big", "--motion", self.clip, "--out", self.dict)
        before = self.dict.read_bytes()
        cases = [(["--frames", "10:12"], "--frames: covers 2 frames"),
                 (["--frames", "10:20", "--stroke", "25"], "--stroke"),
                 (["--frames", "0:40"], "lies outside the motion's 30 frames"),
                 (["--bonemap", self.bonemap], "--bonemap: applies to a BVH file only"),
                 (["--strength", "1.5"], "strength")]
        for extra, message in cases:
            with self.subTest(extra=extra):
                refused = run_cli("dictionary", "add", "--phrase", "big", "--motion", self.clip, *extra,
                                  "--out", self.dict, check=False)
                self.assertEqual(refused.returncode, 2, refused.stderr)
                self.assertIn(message, refused.stderr)
                self.assertEqual(self.dict.read_bytes(), before)
        empty = run_cli("dictionary", "add", "--phrase", "?!", "--motion", self.clip, "--out", self.dict, check=False)
        self.assertIn("phrase", empty.stderr)
        self.assertEqual(self.dict.read_bytes(), before)

    def test_the_python_module_edits_an_in_memory_dictionary_and_files(self):
        d = gesturegen.GestureDictionary()
        self.assertEqual(d.add("wave", str(self.bvh), frames=(4, 28), stroke=16, bone_map=str(self.bonemap)), 0)
        self.assertEqual(d.add("here", wobbling_dir_vecs(10, seed=1), stroke=3, hand="right"), 1)
        self.assertEqual([e["frames"] for e in d.entries], [12, 10])
        d.set(1, strength=0.25, enabled=False)
        self.assertEqual((d.entries[1]["strength"], d.entries[1]["enabled"]), (0.25, False))
        with self.assertRaises(gesturegen.InputError):
            d.set(1, hand="both hands")
        with self.assertRaises(gesturegen.InputError):
            d.add("short", wobbling_dir_vecs(2, seed=1))
        d.write(str(self.dict))
        schema_validator().validate(json.loads(self.dict.read_text()))
        read = gesturegen.read_dictionary(str(self.dict))
        self.assertEqual([e["phrase"] for e in read.entries], ["wave", "here"])
        np.testing.assert_allclose(read.entries[0]["dir_vecs"], d.entries[0]["dir_vecs"], atol=1e-6)
        read.remove(0)
        self.assertEqual(len(read), 1)
        with self.assertRaises(IndexError):
            read.remove(5)


@unittest.skipUnless(has_generator() and DEMO_MODEL.is_file(), "no generator or no bundled model")
class DictionaryGeneration(unittest.TestCase):
    SENTENCE = "Look at this enormous tower, it is really quite tall, and we walked all the way up to the top of it."

    def setUp(self):
        self.dir = scratch(self)
        self.dict = self.dir / "my.dict.json"
        motion = write_clip_json(self.dir / "gesture.clip.json", wobbling_dir_vecs(24, seed=7, amplitude=0.6))
        run_cli("dictionary", "add", "--phrase", "enormous", "--motion", motion, "--stroke", "8", "--out", self.dict)
        run_cli("dictionary", "add", "--phrase", "never spoken here", "--motion", motion, "--out", self.dict)

    def generate(self, text, *extra):
        out = self.dir / f"take{len(list(self.dir.glob('*.clip.json')))}.clip.json"
        result = run_cli("generate", "--text", text, "--out", out, *extra)
        return json.loads(out.read_text()), result.stderr

    def test_a_said_phrase_plays_its_entry_and_the_motion_returns_to_its_own(self):
        plain, _ = self.generate(self.SENTENCE)
        clip, log = self.generate(self.SENTENCE, "--dictionary", self.dict)
        report = clip["provenance"]["gesture_dictionary"]
        self.assertEqual([(p["phrase"], p["match"]) for p in report["played"]], [("enormous", "said")])
        self.assertEqual([(u["entry"], u["reason"]) for u in report["not_played"]], [(1, "is never said")])
        self.assertIn('generate: dictionary: entry 1 "never spoken here": is never said', log)
        onset = next(w for w in clip["transcript"] if w["word"].lower().startswith("enormous"))["start"]
        self.assertLessEqual(abs(report["played"][0]["stroke_frame"] - onset * 15), 1)
        followed, away, away_frames = played_figures(clip, plain, json.loads(self.dict.read_text()))
        self.assertLess(followed[0], 0.1)  # strength 1: the entry itself, from its stroke to its end
        self.assertGreater(away_frames, 40)
        self.assertLess(away, 0.05)        # the generation's own motion away from it

    def test_demo_plays_the_dictionary_on_the_default_character(self):
        out = self.dir / "demo"
        result = run_cli("demo", "--text", self.SENTENCE, "--dictionary", self.dict, "--no-video", "--out", out)
        self.assertIn('demo: dictionary: entry 0 "enormous": plays on both arms', result.stderr)
        clip = json.loads((out / "demo.clip.json").read_text())
        self.assertEqual([p["phrase"] for p in clip["provenance"]["gesture_dictionary"]["played"]], ["enormous"])
        self.assertTrue((out / "demo.glb").is_file())

    def test_a_bad_dictionary_is_refused_before_anything_is_written(self):
        bad = self.dir / "bad.dict.json"
        document = json.loads(self.dict.read_text())
        document["entries"][0]["stroke"] = 99
        bad.write_text(json.dumps(document))
        out = self.dir / "never.clip.json"
        refused = run_cli("generate", "--text", "Hello there.", "--dictionary", bad, "--out", out, check=False)
        self.assertEqual(refused.returncode, 2)
        self.assertIn("bad.dict.json: entries[0].stroke", refused.stderr)
        self.assertFalse(out.exists())
        self.assertFalse((self.dir / "never.wav").exists())

    @unittest.skipUnless(minilm_installed(), "no MiniLM weights: similar phrases are not looked for")
    def test_a_synonym_in_a_sentence_plays_the_entry_and_an_unrelated_word_does_not(self):
        clip, _ = self.generate("They built a huge wall around the old city.", "--dictionary", self.dict)
        played = clip["provenance"]["gesture_dictionary"]["played"]
        self.assertEqual([(p["said"], p["match"]) for p in played], [("huge", "similar")])
        self.assertGreaterEqual(played[0]["similarity"], 0.7)  # the default threshold (gesture_dictionary.h)
        clip, _ = self.generate("The cat sat on the little mat by the door.", "--dictionary", self.dict)
        self.assertEqual(clip["provenance"]["gesture_dictionary"]["played"], [])

    def test_the_python_module_generates_with_a_dictionary_object(self):
        d = gesturegen.read_dictionary(str(self.dict))
        model = gesturegen.load_model(str(DEMO_MODEL))
        clip = model.generate(text=self.SENTENCE, dictionary=d)
        self.assertEqual([p["phrase"] for p in clip["provenance"]["gesture_dictionary"]["played"]], ["enormous"])
        d.set(0, enabled=False)
        clip = model.generate(text=self.SENTENCE, dictionary=d)
        self.assertEqual(clip["provenance"]["gesture_dictionary"]["played"], [])


@unittest.skipUnless(SHARED_DATA and (SHARED_DATA / "bvh").is_dir() and has_generator() and DEMO_MODEL.is_file(),
                     "no ../shared/data/bvh (optional real motion capture) or no generator")
class RealMotionCaptureEntries(unittest.TestCase):
    """Real gestures the model never saw (Bandai motion capture) as entries, each phrase said."""

    def test_the_arms_follow_each_entry_and_return_to_their_own_motion(self):
        folder = scratch(self)
        dictionary = folder / "mocap.dict.json"
        takes = sorted((SHARED_DATA / "bvh").glob("*.bvh"))
        phrases = ["goodbye", "over there", "of course"]
        for phrase, take in zip(phrases, takes):
            run_cli("dictionary", "add", "--phrase", phrase, "--motion", take, "--out", dictionary)
        text = ("Thank you all for coming tonight, it was lovely. I must go now, so goodbye. "
                "If you want a taxi, the rank is over there, just past the bridge. "
                "Will I come back next year? Well, of course, I would love to see you all again.")
        plain = json.loads(self.generate(folder, text).read_text())
        clip = json.loads(self.generate(folder, text, "--dictionary", dictionary).read_text())
        played = clip["provenance"]["gesture_dictionary"]["played"]
        self.assertEqual(sorted(p["phrase"] for p in played), sorted(phrases[:len(takes)]))
        followed, away, away_frames = played_figures(clip, plain, json.loads(dictionary.read_text()))
        print(f"motion-capture entries: arms vs entry {[round(f, 2) for f in followed]}°, "
              f"{away:.2f}° away from them over {away_frames} frames", flush=True)
        self.assertLess(max(followed), 10.0)
        self.assertGreater(away_frames, 0)
        self.assertLess(away, 2.0)

    def generate(self, folder, text, *extra):
        out = folder / f"take{len(list(folder.glob('*.clip.json')))}.clip.json"
        run_cli("generate", "--text", text, "--out", out, *extra)
        return out
