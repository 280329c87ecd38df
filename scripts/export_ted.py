#!/usr/bin/env python3
"""Export the TED Gesture dataset (Yoon et al. 2020) into gesturegen's folder form, which
`gesturegen dataset build --format ted-export` reads.

The original is an LMDB (e.g. ted_dataset/lmdb_train) whose values are pyarrow-0.14-serialised
dicts: {"vid": str, "clips": [{"words": [[word, start_s, end_s], ...], "skeletons_3d":
frames x 10 x 3 (15 fps), "audio_raw": 16 kHz float samples, "start_time", "end_time", ...}]}.
Word times are seconds of the whole video; they are made relative to the clip here.

Run it with `lmdb` and a pyarrow that still has serialize/deserialize (deprecated since 2.0):
tests/oracles/test_export_ted.py runs it for real in tools/venvs/oracles (lmdb 3.0.0, pyarrow
10.0.1, the oldest pyarrow with CPython 3.11 wheels) on a small LMDB it writes in this layout, and
builds the output into a dataset. The dataset itself was written with pyarrow 0.14.1; that 10.0.1
reads those very bytes is not checked here (no copy of the dataset is at hand):
    tools/venvs/oracles/bin/python scripts/export_ted.py ted_dataset/lmdb_train OUT_DIR [--limit N]
Writes per clip VID_NNN.wav (16 kHz mono int16), VID_NNN.json (transcript, seconds),
VID_NNN.clip.json (ted10 dir-vecs, dataset frame, 15 fps) and OUT_DIR/ted_export.json
{"format": "gesturegen-ted-export", "version": 1, "clips": [{"name", "speaker"}]} (speaker = vid).
"""
import argparse
import json
import os
import wave

import numpy as np

# ted10 bones (parent, child), DESIGN §4.
BONES = [(0, 1), (1, 2), (2, 3), (1, 4), (4, 5), (5, 6), (1, 7), (7, 8), (8, 9)]


def dir_vecs(skeletons):
    skeletons = np.asarray(skeletons, dtype=np.float64).reshape(-1, 10, 3)
    vecs = np.stack([skeletons[:, c] - skeletons[:, p] for p, c in BONES], axis=1)
    norms = np.linalg.norm(vecs, axis=2, keepdims=True)
    if np.any(norms < 1e-9):
        raise ValueError("a bone of zero length: no direction")
    return vecs / norms


def write_wav(path, samples):
    pcm = np.clip(np.asarray(samples, dtype=np.float64), -1.0, 1.0)
    pcm = np.round(pcm * 32767).astype("<i2")
    tmp = path + ".tmp"
    with wave.open(tmp, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(16000)
        w.writeframes(pcm.tobytes())
    os.replace(tmp, path)


def write_json(path, value):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(value, f)
    os.replace(tmp, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("lmdb_dir")
    parser.add_argument("out_dir")
    parser.add_argument("--limit", type=int, default=0, help="stop after this many clips (0: all)")
    args = parser.parse_args()
    import lmdb  # only needed here, not to read this file's help
    import pyarrow
    os.makedirs(args.out_dir, exist_ok=True)
    index = {"format": "gesturegen-ted-export", "version": 1, "clips": []}
    env = lmdb.open(args.lmdb_dir, readonly=True, lock=False)
    skipped = 0
    with env.begin(write=False) as txn:
        for _, value in txn.cursor():
            video = pyarrow.deserialize(value)
            vid = str(video["vid"])
            for number, clip in enumerate(video["clips"]):
                name = "%s_%03d" % (vid, number)
                start = float(clip["start_time"])
                try:
                    vecs = dir_vecs(clip["skeletons_3d"])
                except ValueError:
                    skipped += 1
                    continue
                words = [{"word": str(w), "start": max(0.0, float(s) - start), "end": max(0.0, float(e) - start)}
                         for w, s, e in clip["words"]]
                write_wav(os.path.join(args.out_dir, name + ".wav"), clip["audio_raw"])
                write_json(os.path.join(args.out_dir, name + ".json"), words)
                write_json(os.path.join(args.out_dir, name + ".clip.json"), {
                    "format": "gesturegen-clip", "version": 1, "fps": 15, "skeleton": "ted10", "frame": "dataset",
                    "dir_vecs": vecs.round(6).tolist(), "audio": {"path": name + ".wav", "offset_s": 0},
                    "transcript": words,
                    "provenance": {"source": "ted-gesture", "vid": vid, "speaker": vid, "clip": number,
                                   "start_time": start, "end_time": float(clip["end_time"])}})
                index["clips"].append({"name": name, "speaker": vid})
                if args.limit and len(index["clips"]) >= args.limit:
                    break
            if args.limit and len(index["clips"]) >= args.limit:
                break
    write_json(os.path.join(args.out_dir, "ted_export.json"), index)
    print("exported %d clips to %s (%d skipped: zero-length bones)" % (len(index["clips"]), args.out_dir, skipped))


if __name__ == "__main__":
    main()
