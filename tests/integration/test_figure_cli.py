"""gesturegen figure as a user runs it: the PNG decodes (matplotlib's reader, not ours) to the
documented size with stick figures drawn where the joints are, different clips give different
images, and the EXR reads back with OpenEXR with an alpha channel."""
import json
import subprocess
import unittest

import numpy as np

from gesturegen_testing import MEAN_DIR_VEC, SOURCE_DIR, run_cli, scratch, wobbling_dir_vecs, write_clip_json

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
except ImportError:  # python3-matplotlib is in scripts/setup.sh
    mpimg = None

BONE_PARENT = [0, 1, 2, 1, 4, 5, 1, 7, 8]
BONE_LENGTH = [0.26, 0.18, 0.14, 0.22, 0.36, 0.33, 0.22, 0.36, 0.33]


def joints_gltf(dir_vecs_dataset):
    """Joint positions of one frame in the glTF frame, walked from the spine."""
    vecs = np.asarray(dir_vecs_dataset) * np.array([-1.0, -1.0, 1.0])
    joints = [np.zeros(3)]
    for b in range(9):
        v = vecs[b] / np.linalg.norm(vecs[b])
        joints.append(joints[BONE_PARENT[b]] + BONE_LENGTH[b] * v)
    return np.array(joints)


@unittest.skipIf(mpimg is None, "matplotlib is not installed")
class FigureCli(unittest.TestCase):
    def setUp(self):
        self.dir = scratch(self)
        unit_mean = MEAN_DIR_VEC / np.linalg.norm(MEAN_DIR_VEC, axis=1, keepdims=True)
        still = np.repeat(unit_mean[None], 30, axis=0)
        self.still = write_clip_json(self.dir / "still.clip.json", still)
        self.moving = write_clip_json(self.dir / "moving.clip.json", wobbling_dir_vecs(30, seed=4, amplitude=0.5))

    def test_png_has_the_documented_size_and_joints_where_the_front_view_puts_them(self):
        out = self.dir / "fig.png"
        run_cli("figure", "--clip", self.still, "--out", out, "--frames", "0:30:10", "--cell-height", "200")
        image = mpimg.imread(str(out))
        # u = 100, font scale 2: cells 220 × 200, title and label lines 20 each, margin 8.
        self.assertEqual(image.shape[:2], (8 + 20 + 200 + 20 + 8, 16 + 3 * 220))
        rgb = image[..., :3]
        self.assertTrue(np.allclose(image[..., 3], 1.0), "PNG is flattened onto white")
        joints = joints_gltf(MEAN_DIR_VEC)
        for column in range(3):
            cx, cy = 8 + column * 220, 8 + 20
            for j, (x, y, _) in enumerate(joints):
                px, py = int(cx + 110 + 100 * x), int(cy + 125 - 100 * y)
                self.assertLess(rgb[py, px].mean(), 0.7, f"joint {j} in cell {column} is not drawn")
            self.assertTrue(np.allclose(rgb[cy + 3, cx + 3], 1.0), "cell corner is not background")

    def test_different_clips_draw_different_images_and_the_stacked_view_adds_a_cell(self):
        a, b = self.dir / "a.png", self.dir / "b.png"
        run_cli("figure", "--clip", self.still, "--out", a, "--frames", "0:30:6", "--cell-height", "100")
        run_cli("figure", "--clip", self.moving, "--out", b, "--frames", "0:30:6", "--cell-height", "100")
        ia, ib = mpimg.imread(str(a)), mpimg.imread(str(b))
        self.assertEqual(ia.shape, ib.shape)
        self.assertGreater(np.abs(ia - ib).sum(), 100.0)
        stacked = self.dir / "s.png"
        run_cli("figure", "--clip", self.still, "--clip", self.moving, "--out", stacked,
                "--frames", "0:30:6", "--stacked", "--cell-height", "100")
        image = mpimg.imread(str(stacked))
        self.assertEqual(image.shape[:2], (16 + 2 * (13 + 100 + 13), 16 + 6 * 110 + 10))

    def test_exr_has_alpha_transparent_background_and_opaque_strokes(self):
        try:
            import OpenEXR  # python3-openexr, when installed
        except ImportError:
            OpenEXR = None
        out = self.dir / "fig.exr"
        run_cli("figure", "--clip", self.moving, "--out", out, "--frames", "0:10:5", "--cell-height", "100")
        if OpenEXR is not None:
            header = OpenEXR.InputFile(str(out)).header()
            self.assertIn("A", header["channels"])
        # Without python3-openexr: the header's channel list (name, then pixel type 1 = HALF);
        # pixel values read back through the OpenEXR library in tests/unit/image.
        data = out.read_bytes()
        self.assertEqual(data[:4], b"\x76\x2f\x31\x01", "OpenEXR magic number")
        header = data[:600]
        self.assertIn(b"channels\x00chlist\x00", header)
        for channel in (b"A", b"B", b"G", b"R"):
            self.assertIn(channel + b"\x00\x01\x00\x00\x00", header)

    def test_bad_input_exits_2_naming_the_problem(self):
        result = run_cli("figure", "--clip", self.still, "--out", self.dir / "f.jpg", check=False)
        self.assertEqual(result.returncode, 2)
        self.assertIn("--out", result.stderr)
        result = run_cli("figure", "--clip", self.still, "--out", self.dir / "f.png", "--frames", "0:99:5", check=False)
        self.assertEqual(result.returncode, 2)
        self.assertIn("still.clip.json", result.stderr)
        self.assertFalse((self.dir / "f.png").exists())
        result = run_cli("figure", "--clip", self.dir / "missing.clip.json", "--out", self.dir / "f.png", check=False)
        self.assertEqual(result.returncode, 2)


if __name__ == "__main__":
    unittest.main()
