#!/usr/bin/env bash
# The paper's Tables 2 and 3 on a dataset of yours, with one command:
#
#   scripts/reproduce_tables.sh DATASET [--scale small|paper] [--runs DIR] [--out docs/results.md]
#                               [--systems NAME,NAME,...] [--seeds 7,8,9] [--long-form CORPUS]
#                               [--threads N]
#
# Trains (or reuses, when RUNS/NAME/finished exists; an interrupted run resumes) the ten systems
# of the two tables —
#   Table 2: seq2seq, speech2gesture, joint-embedding, trimodal, unet-dynamic, unet-static
#   Table 3: {unet, ast, mixed} × {dynamic, static}
# — from the presets in assets/configs/, and the key systems (speech2gesture, unet-static,
# unet-dynamic) once more for every further training seed of --seeds (runs NAME@SEED; the
# tables give mean ± sd over the seeds). Every system takes its pose autoencoder from the
# unet-static run (`train --init-pose-autoencoder`: the autoencoder is the same network for every
# system on the same data), which is trained first; so the seeds vary the GAN stage, and FGD is
# measured for all in that one feature space. Each system is evaluated on DATASET's test split
# with `gesturegen evaluate` (segment-level: the first 4 ground-truth frames as the seed) and,
# with --long-form CORPUS, on every clip of CORPUS as `gesturegen generate` makes it (a corpus of
# a seed the dataset never saw); the proposed UNet models also with their retrieved values
# shuffled across clips and zeroed (`evaluate --memory`). scripts/results_tables.py writes the page.
# Scales:
#   small  every preset with 10 pose-AE epochs and 15 generator epochs (the preset's own
#          adversarial start, capped at 10): what this 2-core CPU finishes in a few hours on a
#          300-clip synthetic corpus (docs/results.md has the measured times)
#   paper  the presets unchanged (the paper's §4.3 schedule); meant for TED (scripts/export_ted.py)
#          and a fast machine.
# --threads: libtorch threads per training (default 1). On a shared 2-core machine two threads
# ran 30× slower than one (docs/model.md "Training"); on a machine of your own use $(nproc).
# RUNS defaults to out/tables/<scale>; everything there can be deleted to start over.
# --systems trains and evaluates only those (e.g. to spread the work over several sittings, or
# two at a time in two shells); the page is written once every run has its reports.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  echo "usage: $0 DATASET [--scale small|paper] [--runs DIR] [--out FILE.md] [--systems A,B,...] [--seeds 7,8,9]" \
       "[--long-form CORPUS] [--threads N]" >&2
  exit 2
}
[[ $# -ge 1 ]] || usage
dataset=$1; shift
scale=small runs="" out=docs/results.md only="" seeds=7 long_form="" threads=1
while [[ $# -gt 0 ]]; do
  case $1 in
    --scale) scale=${2:?}; shift 2 ;;
    --runs) runs=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --systems) only=${2:?}; shift 2 ;;
    --seeds) seeds=${2:?}; shift 2 ;;
    --long-form) long_form=${2:?}; shift 2 ;;
    --threads) threads=${2:?}; shift 2 ;;
    *) usage ;;
  esac
done
[[ $scale == small || $scale == paper ]] || { echo "$0: --scale is '$scale'; use small or paper" >&2; exit 2; }
[[ -f $dataset/manifest.json ]] || { echo "$0: $dataset: not a dataset folder (no manifest.json; see gesturegen dataset build)" >&2; exit 2; }
[[ -z $long_form || -d $long_form ]] || { echo "$0: --long-form $long_form: no such corpus folder" >&2; exit 2; }
runs=${runs:-out/tables/$scale}
cli=${GESTUREGEN_CLI:-build/bin/gesturegen}
[[ -x $cli ]] || scripts/build.sh
mkdir -p "$runs"

systems=(seq2seq speech2gesture joint-embedding trimodal unet-dynamic unet-static ast-dynamic ast-static mixed-dynamic mixed-static)
key_systems=(speech2gesture unet-static unet-dynamic)
feature_system=unet-static
IFS=, read -r -a seed_list <<< "$seeds"
# Every run: the systems at their preset seed, the key systems at each further seed.
all_runs=("${systems[@]}")
for seed in "${seed_list[@]:1}"; do
  for name in "${key_systems[@]}"; do all_runs+=("$name@$seed"); done
done
selected=("${all_runs[@]}")
if [[ -n $only ]]; then
  IFS=, read -r -a selected <<< "$only"
  for run in "${selected[@]}"; do
    [[ " ${all_runs[*]} " == *" $run "* ]] || { echo "$0: --systems: '$run' is not one of: ${all_runs[*]}" >&2; exit 2; }
  done
fi
# The pose autoencoder (and FGD's feature space) comes from one run, so it is trained first.
[[ " ${selected[*]} " == *" $feature_system "* ]] || selected=("$feature_system" "${selected[@]}")
selected=("$feature_system" $(printf '%s\n' "${selected[@]}" | grep -vx "$feature_system" || true))

# The preset with the scale's schedule (and the run's seed), written beside the run.
scaled_config() {
  local name=$1 seed=$2 target=$3
  /usr/bin/python3 - "$name" "$scale" "$seed" "$target" <<'PY'
import json, sys
name, scale, seed, target = sys.argv[1:]
config = json.load(open(f"assets/configs/{name}.json"))
training = config.setdefault("training", {})
if scale == "small":
    training["pose_ae_epochs"] = 10
    training["gan_epochs"] = 15
    training["adversarial_start_epoch"] = min(training.get("adversarial_start_epoch", 0), 10)
if seed:
    training["seed"] = int(seed)
    config["name"] = f"{config.get('name', name)}@{seed}"
config["description"] = f"{config.get('description', name)} [reproduce_tables.sh --scale {scale}]"
json.dump(config, open(target, "w"), indent=2)
PY
}

train_run() {
  local run_name=$1 run=$runs/$1 name=${1%@*} seed=""
  [[ $run_name == *@* ]] && seed=${run_name#*@}
  if [[ -f $run/model.safetensors && -f $run/finished ]]; then
    echo "== $run_name: trained already ($run)"; return
  fi
  mkdir -p "$run"
  [[ -f $run/scaled_config.json ]] || scaled_config "$name" "$seed" "$run/scaled_config.json"
  local start=()
  if [[ -f $run/checkpoint.safetensors ]]; then
    start=(--resume)
  elif [[ $run_name != "$feature_system" ]]; then
    start=(--init-pose-autoencoder "$runs/$feature_system/model.safetensors")
  fi
  echo "== $run_name: training ($scale)"
  "$cli" train --config "$run/scaled_config.json" --data "$dataset" --out "$run" --threads "$threads" "${start[@]}"
  # A Ctrl-C makes train save and exit 0; only a log that ends "finished" is a finished run.
  if ! tail -n 1 "$run/log.jsonl" | grep -q '"event":"finished"'; then
    echo "$0: $run_name stopped before the end; run the same command again to resume" >&2; exit 130
  fi
  touch "$run/finished"
}

for run in "${selected[@]}"; do train_run "$run"; done
for run in "${selected[@]}"; do
  echo "== $run: evaluating on the test split"
  "$cli" evaluate --model "$runs/$run/model.safetensors" --data "$dataset" --split test \
    --feature-model "$runs/$feature_system/model.safetensors" --out "$runs/$run/report.json"
  if [[ $run == unet-static* || $run == unet-dynamic* ]]; then
    for memory in shuffled zeroed; do
      "$cli" evaluate --model "$runs/$run/model.safetensors" --data "$dataset" --split test --memory "$memory" \
        --feature-model "$runs/$feature_system/model.safetensors" --out "$runs/$run/report_$memory.json" > /dev/null
    done
  fi
  if [[ -n $long_form ]]; then
    echo "== $run: long-form on $long_form"
    "$cli" evaluate --model "$runs/$run/model.safetensors" --corpus "$long_form" --out "$runs/$run/long_form.json"
  fi
done
for run in "${all_runs[@]}"; do
  if [[ ! -f $runs/$run/report.json || ( -n $long_form && ! -f $runs/$run/long_form.json ) ]]; then
    echo "$0: $run has no report yet; the page is written when all ${#all_runs[@]} runs have theirs" >&2; exit 0
  fi
done
/usr/bin/python3 scripts/results_tables.py --runs "$runs" --data "$dataset" --scale "$scale" --out "$out" \
  ${long_form:+--long-form "$long_form"} "${all_runs[@]}"
