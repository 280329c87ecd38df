#!/usr/bin/env bash
# The paper's Tables 2 and 3 on a dataset of yours, with one command:
#
#   scripts/reproduce_tables.sh DATASET [--scale small|paper] [--runs DIR] [--out docs/results.md]
#                               [--systems NAME,NAME,...]
#
# Trains (or reuses, when RUNS/NAME/model.safetensors exists; an interrupted run resumes) the
# ten systems of the two tables —
#   Table 2: seq2seq, speech2gesture, joint-embedding, trimodal, unet-dynamic, unet-static
#   Table 3: {unet, ast, mixed} × {dynamic, static}
# — from the presets in assets/configs/, evaluates each on DATASET's test split with
# `gesturegen evaluate` (FGD in one feature space for all: the unet-static run's pose
# autoencoder), and writes the tables, the training times and a plot of e_div per system with
# scripts/results_tables.py. Scales:
#   small  every preset with 5 pose-AE epochs and 10 generator epochs (the adversarial term from
#          the preset's own epoch, capped at 3): what a 2-core CPU finishes in about an hour on
#          the synthetic corpus (docs/results.md has the measured times)
#   paper  the presets unchanged (the paper's §4.3 schedule); meant for TED (scripts/export_ted.py)
#          and a fast machine. This build's libtorch is CPU-only, so "GPU" means building
#          gesturegen against a CUDA libtorch yourself.
# RUNS defaults to out/tables/<scale>; everything there can be deleted to start over.
# --systems trains and evaluates only those (e.g. to spread the work over several sittings); the
# page is written once every system of both tables has its report.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { echo "usage: $0 DATASET [--scale small|paper] [--runs DIR] [--out FILE.md] [--systems A,B,...]" >&2; exit 2; }
[[ $# -ge 1 ]] || usage
dataset=$1; shift
scale=small runs="" out=docs/results.md only=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --scale) scale=${2:?}; shift 2 ;;
    --runs) runs=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --systems) only=${2:?}; shift 2 ;;
    *) usage ;;
  esac
done
[[ $scale == small || $scale == paper ]] || { echo "$0: --scale is '$scale'; use small or paper" >&2; exit 2; }
[[ -f $dataset/manifest.json ]] || { echo "$0: $dataset: not a dataset folder (no manifest.json; see gesturegen dataset build)" >&2; exit 2; }
runs=${runs:-out/tables/$scale}
cli=${GESTUREGEN_CLI:-build/bin/gesturegen}
[[ -x $cli ]] || scripts/build.sh
mkdir -p "$runs"

systems=(seq2seq speech2gesture joint-embedding trimodal unet-dynamic unet-static ast-dynamic ast-static mixed-dynamic mixed-static)
feature_system=unet-static
selected=("${systems[@]}")
if [[ -n $only ]]; then
  IFS=, read -r -a selected <<< "$only"
  for name in "${selected[@]}"; do
    [[ " ${systems[*]} " == *" $name "* ]] || { echo "$0: --systems: '$name' is not one of: ${systems[*]}" >&2; exit 2; }
  done
  # FGD's feature space comes from one run, so it is trained first whatever was asked.
  [[ " ${selected[*]} " == *" $feature_system "* ]] || selected=("$feature_system" "${selected[@]}")
fi

# The preset with the scale's schedule, written beside the run (the run records it too).
scaled_config() {
  local name=$1 target=$2
  /usr/bin/python3 - "$name" "$scale" "$target" <<'PY'
import json, sys
name, scale, target = sys.argv[1:]
config = json.load(open(f"assets/configs/{name}.json"))
if scale == "small":
    training = config.setdefault("training", {})
    training["pose_ae_epochs"] = 5
    training["gan_epochs"] = 10
    training["adversarial_start_epoch"] = min(training.get("adversarial_start_epoch", 0), 3)
config["description"] = f"{config.get('description', name)} [reproduce_tables.sh --scale {scale}]"
json.dump(config, open(target, "w"), indent=2)
PY
}

train_system() {
  local name=$1 run=$runs/$1
  if [[ -f $run/model.safetensors && -f $run/finished ]]; then
    echo "== $name: trained already ($run)"; return
  fi
  mkdir -p "$run"
  [[ -f $run/scaled_config.json ]] || scaled_config "$name" "$run/scaled_config.json"
  local resume=()
  [[ -f $run/checkpoint.safetensors ]] && resume=(--resume)
  echo "== $name: training ($scale)"
  "$cli" train --config "$run/scaled_config.json" --data "$dataset" --out "$run" --threads "$(nproc)" "${resume[@]}"
  # A Ctrl-C makes train save and exit 0; only a log that ends "finished" is a finished run.
  if ! tail -n 1 "$run/log.jsonl" | grep -q '"event":"finished"'; then
    echo "$0: $name stopped before the end; run the same command again to resume" >&2; exit 130
  fi
  touch "$run/finished"
}

for name in "${selected[@]}"; do train_system "$name"; done
for name in "${selected[@]}"; do
  echo "== $name: evaluating on the test split"
  "$cli" evaluate --model "$runs/$name/model.safetensors" --data "$dataset" --split test \
    --feature-model "$runs/$feature_system/model.safetensors" --out "$runs/$name/report.json"
done
for name in "${systems[@]}"; do
  if [[ ! -f $runs/$name/report.json ]]; then
    echo "$0: $name has no report yet; the page is written when all ${#systems[@]} systems have one" >&2; exit 0
  fi
done
/usr/bin/python3 scripts/results_tables.py --runs "$runs" --data "$dataset" --scale "$scale" --out "$out" "${systems[@]}"
