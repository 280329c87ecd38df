"""Runs inside headless Blender: the gesturegen module built for /usr/bin/python3 imports in
Blender's own Python and works on numpy arrays there."""
import os
import pathlib
import sys

import bpy  # noqa: F401  (proves we are inside Blender)
import numpy as np

build = pathlib.Path(os.environ.get("GESTUREGEN_BUILD_DIR", pathlib.Path(__file__).resolve().parents[2] / "build"))
sys.path.insert(0, str(build / "python"))

import gesturegen  # noqa: E402

assert sys.version_info[:2] == (3, 11), f"Blender runs Python {sys.version}"
assert gesturegen.__version__, "module has no version"

still = np.tile(np.array([0.0, -1.0, 0.0], dtype=np.float32), (20, 9, 1))
moving = still.copy()
moving[:, :, 0] = np.sin(np.arange(20) / 2.0)[:, None]
moving /= np.linalg.norm(moving, axis=2, keepdims=True)
report = gesturegen.metrics(moving, still, thresholds=(90,))
assert report["e_syn"] > 0, report
assert 0.0 <= report["e_absdiv"][90] <= 1.0, report

try:
    gesturegen.read_clip("/nonexistent.clip.json")
except gesturegen.InputError as error:
    assert "/nonexistent.clip.json" in str(error)
else:
    raise AssertionError("reading a missing clip did not raise")

print("gesturegen", gesturegen.__version__, "works inside Blender", bpy.app.version_string)
