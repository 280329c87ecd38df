#!/usr/bin/python3
"""Writes docs/results.md from the runs of scripts/reproduce_tables.sh: the paper's Table 2
(four baselines and the proposed UNet model with dynamic and static memory) and Table 3 (the
three audio backbones × two memory modes) in its layout, with the semantic error and the jitter
ratio beside e_div, FGD, the backbone of every row, mean ± sd over the training seeds where a
system has several runs (NAME@SEED), the long-form measurement on a corpus of another seed, the
memory ablation (the proposed models with their retrieved values shuffled or zeroed), training
times, a bar chart of e_div and the semantic error per system (PNG next to the page), and a list
of the paper's claims with whether these numbers bear each one out. A hand-written discussion,
when docs/results_discussion.md exists, is appended as it is.

    /usr/bin/python3 scripts/results_tables.py --runs RUNS --data DATASET --scale small|paper \\
        [--long-form CORPUS] --out docs/results.md RUN...
"""
import argparse
import datetime
import json
import os
import pathlib
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parent.parent

# (label, system, backbone: what generates the poses)
TABLE2 = [("Seq2Seq", "seq2seq", "GRU encoder–decoder over words (no audio)"),
          ("Speech2Gesture", "speech2gesture", "UNet, no dictionary"),
          ("JointEmbedding", "joint-embedding", "conv encoders + GRU decoder"),
          ("Trimodal", "trimodal", "waveform conv + word TCN + GRU"),
          ("Proposed (dynamic memory)", "unet-dynamic", "UNet + dictionary δ = 0.8"),
          ("Proposed (static memory)", "unet-static", "UNet + dictionary δ = 0")]
TABLE3 = [(f"{label} ({mode} memory)", f"{name}-{mode}", label) for label, name in
          (("UNet", "unet"), ("AST", "ast"), ("Mixed", "mixed")) for mode in ("dynamic", "static")]


def read_json(path):
    return json.loads(path.read_text()) if path.is_file() else None


def read_run(run):
    report = read_json(run / "report.json")
    if report is None:
        sys.exit(f"{run / 'report.json'}: no such file (run scripts/reproduce_tables.sh first)")
    seconds, parameters = 0.0, None
    for line in (run / "log.jsonl").read_text().splitlines():
        record = json.loads(line)
        if record.get("event") in ("finished", "stopped"):
            seconds += record.get("seconds", 0.0)   # a resumed run adds up its parts
        if parameters is None and "parameters" in record:
            parameters = record["parameters"].get("generator_total")
    return {"report": report, "long_form": read_json(run / "long_form.json"),
            "shuffled": read_json(run / "report_shuffled.json"), "zeroed": read_json(run / "report_zeroed.json"),
            "train_seconds": seconds, "parameters": parameters}


def shown(path):
    """A path as the page names it: relative to the repository when inside it."""
    path = pathlib.Path(path)
    try:
        return str(path.resolve().relative_to(REPO))
    except ValueError:
        return path.name


def stat(values, digits):
    values = [v for v in values if v is not None]
    if not values:
        return "n/a"
    if len(values) == 1:
        return f"{values[0]:.{digits}f}"
    return f"{statistics.mean(values):.{digits}f} ± {statistics.stdev(values):.{digits}f}"


def get(report, *keys):
    for key in keys:
        if report is None or key not in report or report[key] is None:
            return None
        report = report[key]
    return report


class Systems:
    """Runs grouped by system: NAME and NAME@SEED are runs of NAME."""

    def __init__(self, loaded):
        self.runs = {}
        for run_name, run in loaded.items():
            self.runs.setdefault(run_name.split("@")[0], []).append(run)

    def values(self, system, source, *keys):
        return [get(run[source], *keys) for run in self.runs.get(system, [])]

    def cell(self, system, source, keys, digits):
        if system not in self.runs:
            return "not run"
        return stat(self.values(system, source, *keys), digits)

    def seeds(self, system):
        return len(self.runs.get(system, []))

    def has(self, *systems):
        return all(system in self.runs for system in systems)


def semantic_cell(s, system, source):
    if not s.has(system):
        return "not run"
    error = s.cell(system, source, ("semantic", "error_deg"), 1)
    ratio = s.cell(system, source, ("semantic", "ratio"), 3)
    return f"{error}° ({ratio})" if error != "n/a" else "n/a"


def table2(s):
    rows = ["| Method | backbone | runs | e_syn ↓ | e_absdiv (90°) | e_div (90°) | e_absdiv (120°) | e_div (120°) | FGD ↓ | "
            "semantic error ↓ (ratio to mean pose) | jitter ratio (→ 1) |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, name, backbone in TABLE2:
        rows.append(f"| {label} | {backbone} | {s.seeds(name)} | {s.cell(name, 'report', ('generated', 'e_syn'), 5)} | "
                    f"{s.cell(name, 'report', ('generated', 'e_absdiv', '90'), 4)} | {s.cell(name, 'report', ('generated', 'e_div', '90'), 2)} | "
                    f"{s.cell(name, 'report', ('generated', 'e_absdiv', '120'), 4)} | {s.cell(name, 'report', ('generated', 'e_div', '120'), 2)} | "
                    f"{s.cell(name, 'report', ('fgd',), 2)} | {semantic_cell(s, name, 'report')} | "
                    f"{s.cell(name, 'report', ('jitter_ratio',), 2)} |")
    truth = next(iter(s.runs.values()))[0]["report"]
    still = get(truth, "semantic", "mean_pose_error_deg")
    rows.append(f"| Ground truth | – | – | 0 | {get(truth, 'ground_truth', 'e_absdiv', '90'):.4f} | – | "
                f"{get(truth, 'ground_truth', 'e_absdiv', '120'):.4f} | – | 0 | 0° (mean pose held still: "
                f"{'n/a' if still is None else f'{still:.1f}°'}) | 1 |")
    return "\n".join(rows)


def long_form_table(s):
    rows = ["| Method | backbone | runs | semantic error ↓ | mean pose held still | ratio ↓ | jitter ratio (→ 1) | e_syn ↓ |",
            "|---|---|---|---|---|---|---|---|"]
    for label, name, backbone in TABLE2 + [(l, n, b) for l, n, b in TABLE3 if not n.startswith("unet")]:
        if not s.has(name):
            continue
        rows.append(f"| {label} | {backbone} | {s.seeds(name)} | {s.cell(name, 'long_form', ('semantic', 'error_deg'), 1)}° | "
                    f"{s.cell(name, 'long_form', ('semantic', 'mean_pose_error_deg'), 1)}° | "
                    f"{s.cell(name, 'long_form', ('semantic', 'ratio'), 3)} | {s.cell(name, 'long_form', ('jitter_ratio',), 2)} | "
                    f"{s.cell(name, 'long_form', ('generated', 'e_syn'), 5)} |")
    return "\n".join(rows)


def ablation_table(s):
    rows = ["| Method | memory read | semantic error ↓ (ratio) | jitter ratio | e_div (90°) | joint MAE ↓ |", "|---|---|---|---|---|---|"]
    for label, name, _ in TABLE2[4:]:
        if not s.has(name):
            continue
        for mode, source in (("normal", "report"), ("shuffled across clips", "shuffled"), ("zeroed", "zeroed")):
            if all(v is None for v in s.values(name, source, "generated")):
                continue
            rows.append(f"| {label} | {mode} | {semantic_cell(s, name, source)} | {s.cell(name, source, ('jitter_ratio',), 2)} | "
                        f"{s.cell(name, source, ('generated', 'e_div', '90'), 2)} | {s.cell(name, source, ('joint_mae',), 4)} |")
    return "\n".join(rows)


def table3(s):
    rows = ["| Method | backbone | runs | e_syn ↓ | e_absdiv (120°) | e_div (120°) | semantic error ↓ (ratio) | jitter ratio | "
            "Time (s) ↓ | segments/s |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for label, name, backbone in TABLE3:
        if not s.has(name):
            continue
        rows.append(f"| {label} | {backbone} | {s.seeds(name)} | {s.cell(name, 'report', ('generated', 'e_syn'), 5)} | "
                    f"{s.cell(name, 'report', ('generated', 'e_absdiv', '120'), 4)} | {s.cell(name, 'report', ('generated', 'e_div', '120'), 2)} | "
                    f"{semantic_cell(s, name, 'report')} | {s.cell(name, 'report', ('jitter_ratio',), 2)} | "
                    f"{s.cell(name, 'report', ('seconds',), 2)} | {s.cell(name, 'report', ('segments_per_s',), 0)} |")
    return "\n".join(rows)


def mean_of(s, system, source, *keys):
    values = [v for v in s.values(system, source, *keys) if v is not None]
    return statistics.mean(values) if values else None


def spread(s, systems, source, *keys):
    """The largest standard deviation over the seeds of any of `systems` (None when none has two runs):
    a difference of means smaller than this is not told apart from the seed-to-seed noise."""
    sds = []
    for name in systems:
        values = [v for v in s.values(name, source, *keys) if v is not None]
        if len(values) >= 2:
            sds.append(statistics.stdev(values))
    return max(sds) if sds else None


def paired_spread(s, system, source_a, source_b, *keys):
    """The standard deviation over the seeds of one system's difference between two evaluations of
    the same runs (None with fewer than two runs)."""
    differences = [a - b for a, b in zip(s.values(system, source_a, *keys), s.values(system, source_b, *keys))
                   if a is not None and b is not None]
    return statistics.stdev(differences) if len(differences) >= 2 else None


def verdict(ok, difference=None, noise=None):
    """holds / does not hold, or, when the difference the claim rests on is within the seeds'
    spread, that the runs cannot tell."""
    if noise is not None and difference is not None and abs(difference) <= noise:
        return f"within the seeds' spread (difference {abs(difference):.3f}, sd up to {noise:.3f}): not shown either way"
    return "holds" if ok else "does not hold"


def claims(s, long_form):
    def e_div(name, t="120"):
        return mean_of(s, name, "report", "generated", "e_div", t) or 0.0

    def semantic(name, source):
        return mean_of(s, name, source, "semantic", "ratio")

    baselines = [n for n in ("seq2seq", "speech2gesture", "joint-embedding", "trimodal") if s.has(n)]
    best_baseline = max(baselines, key=e_div) if baselines else None
    syn = {name: mean_of(s, name, "report", "generated", "e_syn") for _, name, _ in TABLE2}
    table2_names = [n for _, n, _ in TABLE2 if s.has(n)]
    checks = []
    # Each claim with the systems it needs: a claim whose systems were not run is left out.
    claim_list = [
        (("unet-static",), "The static-memory model has the highest e_div of Table 2 (both thresholds)",
         lambda: all(e_div("unet-static", t) >= max(e_div(n, t) for n in table2_names) for t in ("90", "120"))),
        (("unet-static", "unet-dynamic", "speech2gesture"),
         "The dictionary raises e_div over Speech2Gesture (the same generator without it), static and dynamic",
         lambda: e_div("unet-static") > e_div("speech2gesture") and e_div("unet-dynamic") > e_div("speech2gesture")),
        (("unet-static", "unet-dynamic"), "Static memory beats dynamic memory in e_div (UNet)",
         lambda: e_div("unet-static") > e_div("unet-dynamic")),
        (("unet-static",) + ((best_baseline,) if best_baseline else ("no baseline",)),
         f"e_syn stays within 7 % of the best baseline's (best e_div baseline here: {best_baseline})",
         lambda: abs(syn["unet-static"] - syn[best_baseline]) <= 0.07 * syn[best_baseline]),
        (("mixed-dynamic", "unet-dynamic", "ast-dynamic"), "Mixed has the best e_syn and e_div of Table 3 (dynamic memory)",
         lambda: mean_of(s, "mixed-dynamic", "report", "generated", "e_syn") <=
         min(mean_of(s, f"{b}-dynamic", "report", "generated", "e_syn") for b in ("unet", "ast"))
         and e_div("mixed-dynamic") >= max(e_div(f"{b}-dynamic") for b in ("unet", "ast"))),
        (("ast-dynamic", "unet-dynamic"), "AST takes less time than UNet for the test split (dynamic memory)",
         lambda: mean_of(s, "ast-dynamic", "report", "seconds") < mean_of(s, "unet-dynamic", "report", "seconds")),
    ]
    # The e_div difference each claim rests on, for the seeds' spread (claims between systems with
    # several runs; e_div at 120°).
    e_div_margin = {
        "The dictionary raises e_div over Speech2Gesture (the same generator without it), static and dynamic":
            (lambda: min(e_div("unet-static"), e_div("unet-dynamic")) - e_div("speech2gesture"),
             ("unet-static", "unet-dynamic", "speech2gesture")),
        "Static memory beats dynamic memory in e_div (UNet)":
            (lambda: e_div("unet-static") - e_div("unet-dynamic"), ("unet-static", "unet-dynamic")),
    }
    for needed, text, test in claim_list:
        if s.has(*needed):
            margin = e_div_margin.get(text)
            noise = spread(s, margin[1], "report", "generated", "e_div", "120") if margin else None
            checks.append((text, verdict(test(), margin[0]() if margin else None, noise)))
    for source, where in (("report", "segment-level, test split"), ("long_form", "long-form, the other seed's corpus")):
        if source == "long_form" and not long_form:
            continue
        ratios = {n: semantic(n, source) for n in ("speech2gesture", "unet-static", "unet-dynamic")}
        if s.has(*ratios) and all(v is not None for v in ratios.values()):
            # The smaller of the two gains is what the claim rests on.
            gain = min(ratios["speech2gesture"] - ratios["unet-static"], ratios["speech2gesture"] - ratios["unet-dynamic"])
            checks.append((f"The dictionary makes gestures fit the words better than Speech2Gesture, static and dynamic "
                           f"(semantic error ratio {ratios['unet-static']:.3f} / {ratios['unet-dynamic']:.3f} against "
                           f"{ratios['speech2gesture']:.3f}; {where})",
                           verdict(gain > 0, gain, spread(s, ratios, source, "semantic", "ratio"))))
    for name in ("unet-static", "unet-dynamic"):
        if not s.has(name):
            continue
        normal, shuffled = semantic(name, "report"), semantic(name, "shuffled")
        if normal is not None and shuffled is not None:
            checks.append((f"The {name} decoder uses what the memory retrieves: shuffling the retrieved values across clips "
                           f"raises its semantic error ratio ({normal:.3f} → {shuffled:.3f})",
                           verdict(shuffled > normal, shuffled - normal,
                                   paired_spread(s, name, "shuffled", "report", "semantic", "ratio"))))
    return "\n".join(f"- {said}: {text}" for text, said in checks)


def plot(s, systems, path):
    fig, (left, right) = plt.subplots(1, 2, figsize=(14, 4.5))
    width = 0.4
    for k, (t, colour) in enumerate((("90", "C0"), ("120", "C1"))):
        values = [mean_of(s, n, "report", "generated", "e_div", t) or 0.0 for n in systems]
        left.bar([i + (k - 0.5) * width for i in range(len(systems))], values, width, color=colour, label=f"δ = {t}°")
    left.set_xticks(range(len(systems)), systems, rotation=30, ha="right")
    left.set_ylabel("e_div (higher: more diverse)"), left.legend(), left.set_title("e_div per system, test split")
    for k, (source, colour, label) in enumerate((("report", "C2", "segment-level, test split"),
                                                 ("long_form", "C3", "long-form, other seed"))):
        values = [mean_of(s, n, source, "semantic", "ratio") or 0.0 for n in systems]
        right.bar([i + (k - 0.5) * width for i in range(len(systems))], values, width, color=colour, label=label)
    right.axhline(1.0, color="grey", linestyle="--", linewidth=0.8)
    right.axhline(0.7, color="k", linestyle=":", linewidth=0.8)
    right.set_xticks(range(len(systems)), systems, rotation=30, ha="right")
    right.set_ylabel("semantic error / mean pose's (lower: closer to the words' gestures)")
    right.legend(), right.set_title("semantic error ratio per system")
    fig.tight_layout()
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=90)
    tmp.replace(path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=pathlib.Path, required=True)
    parser.add_argument("--data", type=pathlib.Path, required=True)
    parser.add_argument("--scale", required=True)
    parser.add_argument("--long-form", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, required=True)
    parser.add_argument("runs_to_show", nargs="+", metavar="RUN")
    args = parser.parse_args()

    loaded = {name: read_run(args.runs / name) for name in args.runs_to_show}
    s = Systems(loaded)
    systems = list(s.runs)
    manifest = json.loads((args.data / "manifest.json").read_text())
    splits = manifest.get("splits", {})
    plot_path = args.out.with_name(args.out.stem + "_ediv.png")
    plot(s, systems, plot_path)

    training = ["| Run | generator parameters | training wall time (s) |", "|---|---|---|"]
    for name, run in loaded.items():
        parameters = run["parameters"]
        training.append(f"| {name} | {f'{parameters:,}' if parameters else 'n/a'} | {run['train_seconds']:.0f} |")
    training_table = "\n".join(training)
    split_text = ", ".join(f"{k} {v.get('segments', '?')} segments ({v.get('clips', '?')} clips)" for k, v in splits.items())
    command = f"scripts/reproduce_tables.sh {shown(args.data)} --scale {args.scale} --runs {shown(args.runs)}"
    further_seeds = sorted({name.split("@")[1] for name in args.runs_to_show if "@" in name}, key=int)
    if further_seeds:  # the presets' own seed first, as reproduce_tables.sh --seeds takes them
        preset = json.loads((args.runs / "unet-static" / "scaled_config.json").read_text())["training"]["seed"]
        command += f" --seeds {','.join([str(preset)] + further_seeds)}"
    if args.long_form:
        command += f" --long-form {shown(args.long_form)}"
    long_form_section = ""
    if args.long_form:
        long_form_section = f"""
## Long-form, on a corpus of another seed

Every clip of `{shown(args.long_form)}` generated from its WAV and transcript exactly as
`gesturegen generate` makes it (`gesturegen evaluate --corpus`): units of 34 frames every 30, the
first unseeded, each next one seeded by the last; nothing of the ground truth is given. The
semantic error is over every lexicon gesture's hold window of those clips.

{long_form_table(s)}
"""
    page = f"""# Results: the paper's Tables 2 and 3, measured here

Written by `scripts/results_tables.py` from the runs of
`{command}` ({datetime.date.today().isoformat()}, {os.cpu_count()} CPU threads). Every number below
is in `RUNS/RUN/report.json` (and `long_form.json`, `report_shuffled.json`, `report_zeroed.json`)
of that command's runs folder; rerun the command to reproduce them.

- Dataset `{shown(args.data)}`: {split_text}. All systems were trained on its train split and
  evaluated on its test split, every segment seeded with its first 4 ground-truth frames.
- Configs: `assets/configs/NAME.json` with the `{args.scale}` schedule (see
  `scripts/reproduce_tables.sh`); each run keeps its exact config as `scaled_config.json`. A system
  with several runs (NAME@SEED: other training seeds) shows mean ± sd over them.
- Every system took its pose autoencoder from the unet-static run, so FGD compares them in one
  feature space. Joint MAE is over the dir-vec components of frames 4–33.
- Semantic error: the mean angle of the four arm bones to the truth over each lexicon gesture's
  hold window (stroke end → hold end; one-handed gestures on either hand), with the ratio to the
  same error of the corpus's mean pose held still (1 = no better than not gesturing). Jitter
  ratio: e_absdiv at 90° of the generated motion over the ground truth's (docs/model.md).

## Table 2 — baselines and the proposed model

{table2(s)}
{long_form_section}
## Does the decoder use the memory?

The proposed models on the same test split with the values their dictionary retrieved either
permuted across the split (each segment gets the value — and the words — retrieved for a segment
of another clip) or zeroed (`gesturegen evaluate --memory shuffled|zeroed`).

{ablation_table(s)}

## Table 3 — audio backbones

Time is the wall time of `gesturegen evaluate` for the whole test split on this CPU (generation
and scoring).

{table3(s)}

## Training

{training_table}

![e_div and semantic error per system]({plot_path.name})

## The paper's claims, checked against these numbers

{claims(s, args.long_form)}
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
