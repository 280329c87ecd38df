"""The Python module's clip and metrics functions (the ones the Blender add-on uses)."""
import json
import unittest

import numpy as np

import gesturegen
from gesturegen_testing import reference_metrics, scratch, wobbling_dir_vecs, write_clip_json


class ClipFunctions(unittest.TestCase):
    def setUp(self):
        self.dir = scratch(self)

    def test_read_clip_returns_float32_frames_by_9_by_3(self):
        vecs = wobbling_dir_vecs(40, seed=5)
        path = write_clip_json(self.dir / "a.clip.json", vecs, fps=30,
                               transcript=[{"word": "hi", "start": 0.1, "end": 0.3}])
        clip = gesturegen.read_clip(str(path))
        self.assertEqual(clip["dir_vecs"].dtype, np.float32)
        self.assertEqual(clip["dir_vecs"].shape, (40, 9, 3))
        self.assertEqual(clip["fps"], 30)
        self.assertEqual(clip["frame"], "dataset")
        self.assertEqual(clip["transcript"][0]["word"], "hi")
        np.testing.assert_allclose(clip["dir_vecs"], vecs, atol=1e-6)

    def test_write_then_read_round_trips(self):
        vecs = wobbling_dir_vecs(25, seed=6).astype(np.float32)
        path = self.dir / "b.clip.json"
        gesturegen.write_clip(str(path), vecs, fps=15, frame="gltf", audio="speech.wav",
                              provenance={"model": "test", "seed": 3})
        on_disk = json.loads(path.read_text())
        self.assertEqual(on_disk["format"], "gesturegen-clip")
        self.assertEqual(on_disk["frame"], "gltf")
        back = gesturegen.read_clip(str(path))
        np.testing.assert_allclose(back["dir_vecs"], vecs, atol=1e-6)
        self.assertEqual(back["audio"], "speech.wav")
        self.assertEqual(back["provenance"]["seed"], 3)

    def test_flat_27_column_arrays_are_accepted(self):
        vecs = wobbling_dir_vecs(10, seed=7).reshape(10, 27)
        gesturegen.write_clip(str(self.dir / "c.clip.json"), vecs)
        self.assertEqual(gesturegen.read_clip(str(self.dir / "c.clip.json"))["dir_vecs"].shape, (10, 9, 3))

    def test_errors_are_input_errors_naming_the_file(self):
        with self.assertRaises(gesturegen.InputError) as caught:
            gesturegen.read_clip(str(self.dir / "missing.clip.json"))
        self.assertIn("missing.clip.json", str(caught.exception))
        self.assertTrue(issubclass(gesturegen.InputError, ValueError))

    def test_bad_arrays_are_refused_and_nothing_is_written(self):
        target = self.dir / "d.clip.json"
        with self.assertRaises(gesturegen.InputError):
            gesturegen.write_clip(str(target), np.zeros((5, 8, 3)))
        bad = wobbling_dir_vecs(5, seed=8)
        bad[2, 3] = np.nan
        with self.assertRaises(gesturegen.InputError) as caught:
            gesturegen.write_clip(str(target), bad)
        self.assertIn("dir_vecs[2][3]", str(caught.exception))
        self.assertFalse(target.exists())


class MetricsFunction(unittest.TestCase):
    def test_metrics_match_the_equations(self):
        g, r = wobbling_dir_vecs(90, seed=9, amplitude=0.6), wobbling_dir_vecs(90, seed=10)
        result = gesturegen.metrics(g, r, thresholds=(45, 90, 120))
        e_syn, absdiv = reference_metrics(g.astype(np.float32), r.astype(np.float32), (45, 90, 120))
        self.assertAlmostEqual(result["e_syn"], e_syn, places=6)
        for t in (45, 90, 120):
            self.assertAlmostEqual(result["e_absdiv"][t], absdiv[t], places=9)
        self.assertAlmostEqual(result["e_div"][90], absdiv[90] / e_syn, places=3)

    def test_unequal_lengths_raise(self):
        with self.assertRaises(gesturegen.InputError):
            gesturegen.metrics(wobbling_dir_vecs(10, 1), wobbling_dir_vecs(11, 2))


if __name__ == "__main__":
    unittest.main()
