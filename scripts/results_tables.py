#!/usr/bin/python3
"""Writes docs/results.md from the runs of scripts/reproduce_tables.sh: the paper's Table 2
(four baselines and the proposed UNet model with dynamic and static memory) and Table 3 (the
three audio backbones × two memory modes) in its layout, with FGD, joint MAE and training
times beside them, a bar chart of e_div per system (PNG next to the page), and a list of the
paper's claims with whether these numbers bear each one out. A hand-written discussion, when
docs/results_discussion.md exists, is appended as it is.

    /usr/bin/python3 scripts/results_tables.py --runs RUNS --data DATASET --scale small|paper \
        --out docs/results.md SYSTEM...
"""
import argparse
import datetime
import json
import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TABLE2 = [("Seq2Seq", "seq2seq"), ("Speech2Gesture", "speech2gesture"), ("JointEmbedding", "joint-embedding"),
          ("Trimodal", "trimodal"), ("Proposed (dynamic memory)", "unet-dynamic"),
          ("Proposed (static memory)", "unet-static")]
TABLE3 = [(f"{label} ({mode} memory)", f"{name}-{mode}") for label, name in
          (("UNet", "unet"), ("AST", "ast"), ("Mixed", "mixed")) for mode in ("dynamic", "static")]


def read_run(run):
    report_path = run / "report.json"
    if not report_path.is_file():
        sys.exit(f"{report_path}: no such file (run scripts/reproduce_tables.sh first)")
    report = json.loads(report_path.read_text())
    seconds = 0.0
    for line in (run / "log.jsonl").read_text().splitlines():
        record = json.loads(line)
        if record.get("event") in ("finished", "stopped"):
            seconds += record.get("seconds", 0.0)   # a resumed run adds up its parts
    parameters = None
    for line in (run / "log.jsonl").read_text().splitlines():
        record = json.loads(line)
        if "parameters" in record:
            parameters = record["parameters"].get("generator_total")
            break
    return {"report": report, "train_seconds": seconds, "parameters": parameters}


def number(value, digits=5):
    return "n/a" if value is None else f"{value:.{digits}f}"


def table2(runs):
    rows = ["| Method | e_syn ↓ | e_absdiv ↑ (90°) | e_div ↑ (90°) | e_absdiv ↑ (120°) | e_div ↑ (120°) | FGD ↓ | joint MAE ↓ |",
            "|---|---|---|---|---|---|---|---|"]
    for label, name in TABLE2:
        g, r = runs[name]["generated"], runs[name]
        rows.append(f"| {label} | {number(g['e_syn'])} | {number(g['e_absdiv']['90'])} | {number(g['e_div']['90'], 3)} | "
                    f"{number(g['e_absdiv']['120'])} | {number(g['e_div']['120'], 3)} | {number(r['fgd'], 3)} | "
                    f"{number(r['joint_mae'], 4)} |")
    truth = runs[TABLE2[0][1]]["ground_truth"]
    rows.append(f"| Ground truth | 0 | {number(truth['e_absdiv']['90'])} | – | {number(truth['e_absdiv']['120'])} | – | 0 | 0 |")
    return "\n".join(rows)


def table3(runs):
    rows = ["| Method | e_syn ↓ | e_absdiv ↑ (120°) | e_div ↑ (120°) | Time (s) ↓ | segments/s |",
            "|---|---|---|---|---|---|"]
    for label, name in TABLE3:
        g, r = runs[name]["generated"], runs[name]
        rows.append(f"| {label} | {number(g['e_syn'])} | {number(g['e_absdiv']['120'])} | {number(g['e_div']['120'], 3)} | "
                    f"{r['seconds']:.2f} | {r['segments_per_s']:.0f} |")
    return "\n".join(rows)


def claims(runs):
    def e_div(name, t="120"):
        return runs[name]["generated"]["e_div"][t] or 0.0

    baselines = ["seq2seq", "speech2gesture", "joint-embedding", "trimodal"]
    best_baseline = max(baselines, key=e_div)
    syn = {name: runs[name]["generated"]["e_syn"] for _, name in TABLE2}
    checks = [
        ("The static-memory model has the highest e_div of Table 2 (both thresholds)",
         all(e_div("unet-static", t) >= max(e_div(n, t) for _, n in TABLE2) for t in ("90", "120"))),
        ("The dictionary raises e_div over Speech2Gesture (the same generator without it), static and dynamic",
         e_div("unet-static") > e_div("speech2gesture") and e_div("unet-dynamic") > e_div("speech2gesture")),
        ("Static memory beats dynamic memory in e_div (UNet)", e_div("unet-static") > e_div("unet-dynamic")),
        (f"e_syn stays within 7 % of the best baseline's (best e_div baseline here: {best_baseline})",
         abs(syn["unet-static"] - syn[best_baseline]) <= 0.07 * syn[best_baseline]),
        ("Mixed has the best e_syn and e_div of Table 3 (dynamic memory)",
         runs["mixed-dynamic"]["generated"]["e_syn"] <= min(runs[f"{b}-dynamic"]["generated"]["e_syn"] for b in ("unet", "ast"))
         and e_div("mixed-dynamic") >= max(e_div(f"{b}-dynamic") for b in ("unet", "ast"))),
        ("AST takes less time than UNet for the test split (dynamic memory)",
         runs["ast-dynamic"]["seconds"] < runs["unet-dynamic"]["seconds"]),
    ]
    return "\n".join(f"- {'holds' if ok else 'does not hold'}: {text}" for text, ok in checks)


def plot(runs, systems, path):
    fig, ax = plt.subplots(figsize=(10, 4))
    width = 0.4
    for k, (t, colour) in enumerate((("90", "C0"), ("120", "C1"))):
        values = [runs[s]["generated"]["e_div"][t] or 0.0 for s in systems]
        ax.bar([i + (k - 0.5) * width for i in range(len(systems))], values, width, color=colour, label=f"δ = {t}°")
    ax.set_xticks(range(len(systems)), systems, rotation=30, ha="right")
    ax.set_ylabel("e_div (higher: more diverse)"), ax.legend(), ax.set_title("e_div per system, test split")
    fig.tight_layout()
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=90)
    tmp.replace(path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=pathlib.Path, required=True)
    parser.add_argument("--data", type=pathlib.Path, required=True)
    parser.add_argument("--scale", required=True)
    parser.add_argument("--out", type=pathlib.Path, required=True)
    parser.add_argument("systems", nargs="+")
    args = parser.parse_args()

    loaded = {name: read_run(args.runs / name) for name in args.systems}
    runs = {name: run["report"] for name, run in loaded.items()}
    manifest = json.loads((args.data / "manifest.json").read_text())
    splits = manifest.get("splits", {})
    plot_path = args.out.with_name(args.out.stem + "_ediv.png")
    plot(runs, args.systems, plot_path)

    training = ["| System | generator parameters | training wall time (s) |", "|---|---|---|"]
    for name in args.systems:
        parameters = loaded[name]["parameters"]
        training.append(f"| {name} | {f'{parameters:,}' if parameters else 'n/a'} | {loaded[name]['train_seconds']:.0f} |")
    training_table = "\n".join(training)
    split_text = ", ".join(f"{k} {v.get('segments', '?')} segments" for k, v in splits.items())
    page = f"""# Results: the paper's Tables 2 and 3, measured here

Written by `scripts/results_tables.py` from the runs of
`scripts/reproduce_tables.sh {args.data} --scale {args.scale}` ({datetime.date.today().isoformat()},
{os.cpu_count()} CPU threads). Every number below is in `{args.runs}/NAME/report.json`; rerun the
command to reproduce them.

- Dataset: `{args.data}` — {split_text}. All systems were trained on its train split and
  evaluated on its test split, every segment seeded with its first 4 ground-truth frames.
- Configs: `assets/configs/NAME.json` with the `{args.scale}` schedule (see
  `scripts/reproduce_tables.sh`); each run keeps the exact config as `scaled_config.json`.
- FGD is measured for all systems in one feature space: the pose autoencoder of the
  unet-static run. Joint MAE is over the dir-vec components of frames 4–33.

## Table 2 — baselines and the proposed model

{table2(runs)}

## Table 3 — audio backbones

Time is the wall time of `gesturegen evaluate` for the whole test split on this CPU (generation
and scoring).

{table3(runs)}

## Training

{training_table}

![e_div per system]({plot_path.name})

## The paper's claims, checked against these numbers

{claims(runs)}
"""
    discussion = args.out.with_name("results_discussion.md")
    if discussion.is_file():
        page += "\n" + discussion.read_text()
    tmp = args.out.with_name(f".{args.out.name}.tmp")
    tmp.write_text(page)
    tmp.replace(args.out)
    print(f"wrote {args.out} and {plot_path}")


if __name__ == "__main__":
    main()
