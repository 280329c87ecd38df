"""Writes a synthetic ted10 gesture clip (DESIGN §8 clip JSON, dataset frame) for retargeting
tests and renders: the dataset mean pose with the arms and head moving through typical gesture
poses (beats in front of the chest, one arm raised, a head turn). Pure Python, no numpy needed.

usage: python3 make_test_clip.py OUT.clip.json [--frames N] [--fps F] [--belly]
--belly: instead, the upper arms hang and the forearms swing from pointing forward to pointing
across the belly and back over the clip (a direction-exact retarget drives the hands into the
body: what docs/retargeting.md's hands-out-of-the-body figure shows).
"""
import argparse
import json
import math

# ted10 mean direction vectors, dataset frame (up -y, left -x, forward +z), DESIGN §4.
MEAN = [
    (0.0154009, -0.9690125, -0.0884354), (-0.0022264, -0.8655276, 0.4342174),
    (-0.0035145, -0.8755367, -0.4121039), (-0.9236511, 0.3061306, -0.0012415),
    (-0.5155854, 0.8129665, 0.0871897), (0.2348464, 0.1846561, 0.8091402),
    (0.9271948, 0.2960011, -0.013189), (0.5233978, 0.8092403, 0.0725451),
    (-0.2037076, 0.1924306, 0.8196916),
]
UP, LEFT, FORWARD = (0, -1, 0), (-1, 0, 0), (0, 0, 1)


def norm(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def mix(*terms):
    out = [0.0, 0.0, 0.0]
    for weight, v in terms:
        for i in range(3):
            out[i] += weight * v[i]
    return norm(out)


def rotate(v, axis, angle):
    """Rodrigues rotation of v about unit axis by angle (radians)."""
    axis = norm(axis)
    c, s = math.cos(angle), math.sin(angle)
    dot = sum(a * b for a, b in zip(axis, v))
    cross = (axis[1] * v[2] - axis[2] * v[1], axis[2] * v[0] - axis[0] * v[2], axis[0] * v[1] - axis[1] * v[0])
    return tuple(v[i] * c + cross[i] * s + axis[i] * dot * (1 - c) for i in range(3))


def pose(t):
    """Frame at time t seconds: a list of 9 unit vectors."""
    vecs = [norm(v) for v in MEAN]
    phase = 0.5 - 0.5 * math.cos(2 * math.pi * t / 4.0)  # 0 → 1 → 0 every 4 s
    # Left arm: raise the upper arm forward and out, forearm pointing up-forward (a gesture).
    vecs[4] = mix((1 - phase, vecs[4]), (phase * 0.8, FORWARD), (phase * 0.6, LEFT), (phase * 0.1, UP))
    vecs[5] = mix((1 - phase, vecs[5]), (phase, FORWARD), (phase * 0.9, UP))
    # Right arm: beats in front of the chest.
    beat = math.sin(2 * math.pi * t * 1.5)
    vecs[7] = mix((1.0, vecs[7]), (0.5, FORWARD))
    vecs[8] = mix((1.0, FORWARD), (0.35 + 0.3 * beat, UP), (0.5, LEFT))
    # Head turn and nod.
    turn = 0.35 * math.sin(2 * math.pi * t / 3.0)
    for b in (1, 2):
        vecs[b] = rotate(vecs[b], UP, turn)
    # A slight lean of the torso.
    vecs[0] = rotate(vecs[0], LEFT, -0.1 * phase)
    return [list(v) for v in vecs]


def belly_pose(t, span):
    """Frame at time t of `span` seconds: forearms forward → across the belly → forward."""
    vecs = [norm(v) for v in MEAN]
    s = 0.5 - 0.5 * math.cos(2 * math.pi * t / span)
    for upper, fore, medial in ((4, 5, -LEFT[0]), (7, 8, LEFT[0])):
        vecs[upper] = norm((-0.3 * medial, 1.0, 0.15))  # hanging, a little out and forward
        forward, across = norm((0.0, 0.25, 1.0)), norm((medial, 0.1, 0.25))
        vecs[fore] = mix((1 - s, forward), (s, across))
    return [list(v) for v in vecs]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("out")
    parser.add_argument("--frames", type=int, default=60)
    parser.add_argument("--fps", type=float, default=15)
    parser.add_argument("--belly", action="store_true")
    args = parser.parse_args()
    span = (args.frames - 1) / args.fps
    frames = [belly_pose(f / args.fps, span) if args.belly else pose(f / args.fps) for f in range(args.frames)]
    clip = {"format": "gesturegen-clip", "version": 1, "fps": args.fps, "skeleton": "ted10",
            "frame": "dataset", "dir_vecs": frames}
    with open(args.out, "w") as f:
        json.dump(clip, f)


if __name__ == "__main__":
    main()
