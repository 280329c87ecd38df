"""Shared helpers for the integration tests: where the CLI and the samples are, scratch folders,
and clip files written independently of gesturegen's own writer."""
import json
import os
import pathlib
import subprocess
import tempfile

import numpy as np

SOURCE_DIR = pathlib.Path(os.environ.get("GESTUREGEN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BUILD_DIR = pathlib.Path(os.environ.get("GESTUREGEN_BUILD_DIR", SOURCE_DIR / "build"))
CLI = pathlib.Path(os.environ.get("GESTUREGEN_CLI", BUILD_DIR / "bin" / "gesturegen"))
_shared = pathlib.Path(os.environ.get("GESTUREGEN_SHARED_DATA", SOURCE_DIR.parent / "shared" / "data"))
SHARED_DATA = _shared if _shared.is_dir() else None

MEAN_DIR_VEC = np.array([
    (0.0154009, -0.9690125, -0.0884354), (-0.0022264, -0.8655276, 0.4342174),
    (-0.0035145, -0.8755367, -0.4121039), (-0.9236511, 0.3061306, -0.0012415),
    (-0.5155854, 0.8129665, 0.0871897), (0.2348464, 0.1846561, 0.8091402),
    (0.9271948, 0.2960011, -0.013189), (0.5233978, 0.8092403, 0.0725451),
    (-0.2037076, 0.1924306, 0.8196916)], dtype=np.float64)


def scratch(testcase):
    """A temporary folder removed when the test case ends."""
    folder = tempfile.TemporaryDirectory(prefix="gesturegen-it-")
    testcase.addCleanup(folder.cleanup)
    return pathlib.Path(folder.name)


# A folder name that breaks anything which pastes paths into shell lines or format strings:
# spaces, both quotes, $( ), backticks, ; & |, a glob, ffmpeg's '%' pattern, Blender's '#' frame
# placeholder, and non-ASCII letters.
HOSTILE_NAME = "it's a \"hostile\" $(touch pwned) `id`; & | * %d #1 ünïcödé 日本"


def hostile_scratch(testcase):
    """A temporary folder removed when the test case ends, whose own name is HOSTILE_NAME."""
    folder = scratch(testcase) / HOSTILE_NAME
    folder.mkdir()
    return folder


def run_cli(*args, check=True):
    """Runs build/bin/gesturegen; returns the CompletedProcess (text mode)."""
    result = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"gesturegen {' '.join(map(str, args))} exited {result.returncode}:\n"
                             f"{result.stdout}\n{result.stderr}")
    return result


def wobbling_dir_vecs(frames, seed, amplitude=0.3):
    """Unit direction vectors near the mean pose that move smoothly and randomly."""
    rng = np.random.default_rng(seed)
    t = np.arange(frames)[:, None, None] / 15.0
    phase = rng.uniform(0, 2 * np.pi, size=(1, 9, 3))
    freq = rng.uniform(0.3, 2.0, size=(1, 9, 3))
    vecs = MEAN_DIR_VEC[None] + amplitude * np.sin(2 * np.pi * freq * t + phase)
    return vecs / np.linalg.norm(vecs, axis=2, keepdims=True)


def write_clip_json(path, dir_vecs, fps=15, frame="dataset", **extra):
    """Writes a clip with Python's json module, not gesturegen's writer."""
    document = {"format": "gesturegen-clip", "version": 1, "fps": fps, "skeleton": "ted10",
                "frame": frame, "dir_vecs": np.asarray(dir_vecs).tolist(), **extra}
    pathlib.Path(path).write_text(json.dumps(document))
    return path


def reference_metrics(generated, reference, thresholds=(90, 120)):
    """The paper's §4.1 metrics written directly from its equations, for comparison."""
    g = np.asarray(generated, dtype=np.float64)
    r = np.asarray(reference, dtype=np.float64)
    vg, vr = np.diff(g, axis=0), np.diff(r, axis=0)            # (l-1, 9, 3)
    e_syn = np.mean(np.abs(np.linalg.norm(vg, axis=2) - np.linalg.norm(vr, axis=2)))
    a, b = vg[1:], vg[:-1]
    norms = np.linalg.norm(a, axis=2) * np.linalg.norm(b, axis=2)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos = np.where(norms > 0, np.sum(a * b, axis=2) / norms, 1.0)
    angles = np.degrees(np.arccos(np.clip(cos, -1, 1)))        # (l-2, 9)
    absdiv = {t: float(np.mean(np.sum(angles > t, axis=0) / (len(g) - 2))) for t in thresholds}
    return e_syn, absdiv
