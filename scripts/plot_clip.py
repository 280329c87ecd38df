#!/usr/bin/python3
"""Stick figures of a ted10 clip (*.clip.json) as a PNG: front view (x right, up) and side view
(z forward, up) for a few frames. Usage:
    scripts/plot_clip.py CLIP.clip.json OUT.png [--frames 0 10 20 ...] [--count 6]
Vectors in the dataset frame (up is -y) are drawn with up at the top; gltf-frame clips are
converted first ((x, y, z) -> (-x, -y, z))."""
import argparse
import json

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

BONES = [(0, 1, 0.26), (1, 2, 0.18), (2, 3, 0.14), (1, 4, 0.22), (4, 5, 0.36), (5, 6, 0.33),
         (1, 7, 0.22), (7, 8, 0.36), (8, 9, 0.33)]
COLOURS = ["k", "k", "k", "tab:blue", "tab:blue", "tab:blue", "tab:red", "tab:red", "tab:red"]


def joints(pose):
    p = np.zeros((10, 3))
    for b, (parent, child, length) in enumerate(BONES):
        v = np.asarray(pose[b], dtype=float)
        p[child] = p[parent] + length * v / max(np.linalg.norm(v), 1e-9)
    return p


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("clip")
    parser.add_argument("out")
    parser.add_argument("--frames", type=int, nargs="*")
    parser.add_argument("--count", type=int, default=6)
    args = parser.parse_args()
    clip = json.load(open(args.clip))
    vecs = np.asarray(clip["dir_vecs"], dtype=float)
    if clip.get("frame") == "gltf":
        vecs = vecs * np.array([-1.0, -1.0, 1.0])
    frames = args.frames or list(np.linspace(0, len(vecs) - 1, args.count).astype(int))
    words = clip.get("transcript") or []
    fig, axes = plt.subplots(2, len(frames), figsize=(2.2 * len(frames), 4.6), squeeze=False)
    for i, f in enumerate(frames):
        p = joints(vecs[f])
        t = f / clip.get("fps", 15)
        word = next((w["word"] for w in words if w["start"] <= t < w["end"]), "")
        for row, (axis, label) in enumerate([(0, "front (x: char's right)"), (2, "side (z: forward)")]):
            ax = axes[row][i]
            for b, (parent, child, _) in enumerate(BONES):
                ax.plot([p[parent, axis], p[child, axis]], [-p[parent, 1], -p[child, 1]], COLOURS[b], lw=2)
            ax.plot(p[:, axis], -p[:, 1], "o", ms=2, color="gray")
            ax.set_xlim(-0.8, 0.8)
            ax.set_ylim(-0.7, 0.8)
            ax.set_aspect("equal")
            ax.axvline(0, color="0.85", lw=0.5)
            ax.set_xticks([])
            ax.set_yticks([])
            if row == 0:
                ax.set_title(f"f{f} {word}", fontsize=8)
            if i == 0:
                ax.set_ylabel(label, fontsize=7)
    fig.suptitle(args.clip.split("/")[-1] + "  (blue: left arm, red: right arm)", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=90)


if __name__ == "__main__":
    main()
