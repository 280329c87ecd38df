#!/usr/bin/python3
"""Draws the training curves of a `gesturegen train` run folder (RUN/log.jsonl) to a PNG:
the pose-autoencoder loss, the generator's L1 and adversarial terms, the discriminator loss,
the triplet loss, the validation L1 of each epoch against the mean-pose baseline, the paper's
metrics on the validation split each epoch (e_syn, FGD, e_div at each threshold), the quality
measures (semantic error against the mean pose's, jitter ratio) and what the dictionary's reads
and writes did each epoch (shares of lookups answered by never-written slots or by the segment's
own clip, merges against new slots, triplet terms that fired).

    /usr/bin/python3 scripts/plot_training.py RUN [--out RUN/training.png]
"""
import argparse
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_log(path):
    records = []
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        if not line.strip():
            continue
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError as error:
            sys.exit(f"{path}: line {number}: not JSON ({error})")
    return records


def series(records, stage, key, event=None):
    xs, ys = [], []
    for r in records:
        if r.get("stage") == stage and r.get("event") == event and key in r:
            xs.append(r["step"] if event is None else r["epoch"] + 1)
            ys.append(r[key])
    return xs, ys


def smooth(values, window=20):
    out, total = [], 0.0
    for i, v in enumerate(values):
        total += v
        if i >= window:
            total -= values[i - window]
        out.append(total / min(i + 1, window))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path)
    args = parser.parse_args()
    log = args.run / "log.jsonl"
    if not log.is_file():
        sys.exit(f"{log}: no such file (is {args.run} a gesturegen train run folder?)")
    records = read_log(log)
    out = args.out or args.run / "training.png"

    fig, axes = plt.subplots(3, 3, figsize=(17, 10.5))
    ax = axes[0][0]
    x, y = series(records, "pose-ae", "loss_pose_ae")
    ax.plot(x, y, alpha=0.3, color="C0")
    ax.plot(x, smooth(y), color="C0", label="pose AE loss (L1 + velocity L1)")
    ax.set_yscale("log"), ax.set_xlabel("step"), ax.set_title("pose autoencoder"), ax.legend()

    ax = axes[0][1]
    for key, colour in (("l1", "C1"), ("adv_g", "C2"), ("loss_d", "C3")):
        x, y = series(records, "gan", key)
        if y:
            ax.plot(x, smooth(y), color=colour, label=key)
    ax.set_xlabel("step"), ax.set_title("GAN stage (smoothed over 20 batches)"), ax.legend()

    ax = axes[1][0]
    x, y = series(records, "gan", "triplet")
    if y:
        ax.plot(x, smooth(y), color="C4", label="triplet loss (query encoder)")
    ax.set_xlabel("step"), ax.set_title("dictionary"), ax.legend()

    ax = axes[1][1]
    for stage, key, label in (("pose-ae", "pose_ae_l1", "pose AE reconstruction"),
                              ("gan", "l1", "generator")):
        x, y = series(records, stage, key, event="validation")
        if y:
            ax.plot(x, y, marker="o", label=f"{label} (validation L1)")
    baseline = [r["mean_pose_l1"] for r in records if r.get("event") == "validation" and "mean_pose_l1" in r]
    if baseline:
        ax.axhline(baseline[-1], color="grey", linestyle="--", label="always the mean pose")
    ax.set_xlabel("epoch of its stage"), ax.set_title("validation"), ax.legend()

    validations = [r for r in records if r.get("stage") == "gan" and r.get("event") == "validation" and "e_syn" in r]
    epochs = [r["epoch"] + 1 for r in validations]
    ax = axes[0][2]
    if validations:
        ax.plot(epochs, [r["e_syn"] for r in validations], marker="o", color="C5", label="e_syn (lower is better)")
        ax.set_ylabel("e_syn")
        fgd = [(e, r["fgd"]) for e, r in zip(epochs, validations) if r.get("fgd") is not None]
        if fgd:
            twin = ax.twinx()
            twin.plot(*zip(*fgd), marker="s", color="C6", label="FGD")
            twin.set_ylabel("FGD"), twin.legend(loc="upper right")
        ax.legend(loc="upper left")
    ax.set_xlabel("GAN epoch"), ax.set_title("validation: synchronisation and FGD")

    ax = axes[1][2]
    for threshold in (validations[-1]["e_div"] if validations else {}):
        ys = [(e, r["e_div"][threshold]) for e, r in zip(epochs, validations) if r["e_div"].get(threshold) is not None]
        if ys:
            ax.plot(*zip(*ys), marker="o", label=f"e_div at {threshold}°")
    ax.set_xlabel("GAN epoch"), ax.set_title("validation: e_div (higher is more diverse)")
    if validations:
        ax.legend()

    ax = axes[2][0]
    semantic = [(e, r["semantic"]) for e, r in zip(epochs, validations) if r.get("semantic")]
    if semantic:
        ax.plot([e for e, _ in semantic], [s["error_deg"] for _, s in semantic], marker="o", color="C1",
                label="semantic error (°)")
        ax.plot([e for e, _ in semantic], [s["mean_pose_error_deg"] for _, s in semantic], linestyle="--",
                color="grey", label="mean pose held still (°)")
        ax.legend(loc="upper left")
    ax.set_ylabel("degrees")
    jitter = [(e, r["jitter_ratio"]) for e, r in zip(epochs, validations) if r.get("jitter_ratio") is not None]
    if jitter:
        twin = ax.twinx()
        twin.plot(*zip(*jitter), marker="s", color="C3", label="jitter ratio")
        twin.axhline(1.0, color="C3", linestyle=":", linewidth=0.8)
        twin.set_ylabel("jitter ratio (e_absdiv 90°, generated / truth)"), twin.legend(loc="upper right")
    ax.set_xlabel("GAN epoch"), ax.set_title("validation: meaning and smoothness")

    retrieval = [(e, r["retrieval"]) for e, r in zip(epochs, validations) if r.get("retrieval")]
    ax = axes[2][1]
    if retrieval:
        xs = [e for e, _ in retrieval]
        for key, label in (("answered_unwritten", "answered by never-written slots"),
                           ("answered_own_clip", "answered by the segment's own clip"),
                           ("triplet_candidates", "triplet: positive and negative among k"),
                           ("triplet_fired", "triplet terms that fired")):
            ax.plot(xs, [r[key] for _, r in retrieval], marker="o", label=label)
        ax.set_ylim(-0.02, 1.02), ax.legend(fontsize=8)
    ax.set_xlabel("GAN epoch"), ax.set_ylabel("share of lookups"), ax.set_title("dictionary reads")

    ax = axes[2][2]
    if retrieval:
        xs = [e for e, _ in retrieval]
        for key, label in (("merges", "merged into a slot (eq. 9)"), ("own_refreshes", "… its own slot refreshed"),
                           ("new_slots", "new slot (eq. 10)")):
            ax.plot(xs, [r[key] for _, r in retrieval], marker="o", label=label)
        twin = ax.twinx()
        twin.plot(xs, [r["written_slots"] / max(r["memory_size"], 1) for _, r in retrieval], color="k",
                  linestyle="--", label="slots written / memory size")
        twin.set_ylim(-0.02, 1.02), twin.legend(loc="lower right", fontsize=8)
        ax.set_ylim(-0.02, 1.02), ax.legend(loc="upper right", fontsize=8)
    ax.set_xlabel("GAN epoch"), ax.set_ylabel("share of updates"), ax.set_title("dictionary writes")

    # The model's name from the run's config, not the folder's path: a figure that goes into the
    # docs must not carry the path of the machine that made it.
    config = args.run / "config.json"
    name = json.loads(config.read_text()).get("name") if config.is_file() else None
    fig.suptitle(f"gesturegen train: {name or args.run.resolve().name}")
    fig.tight_layout(rect=(0, 0, 1, 0.97))  # room for the title above the top row's titles
    tmp = out.with_name(f".{out.name}.tmp.png")
    fig.savefig(tmp, dpi=90)
    tmp.replace(out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
