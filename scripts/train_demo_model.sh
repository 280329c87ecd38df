#!/usr/bin/env bash
# Makes the bundled demo model, assets/models/demo.safetensors, from scratch with our own code:
#   1. the synthetic corpus: 300 clips, 4 speakers, seed 1 (docs/synthetic_corpus.md)
#   2. a dataset of it (34-frame segments at stride 10, split by clip, seed 1)
#   3. `gesturegen train` with assets/configs/demo.json (the paper's UNet + static memory, the
#      unet-static preset with the adversarial term starting after 10 L1-only GAN epochs)
# Work files go to ${GESTUREGEN_WORK:-out/demo-model}. See docs/model.md for the measured time.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
work=${GESTUREGEN_WORK:-out/demo-model}
mkdir -p "$work"
cli=build/bin/gesturegen

start=$(date +%s)
[[ -f "$work/corpus/corpus.json" ]] || "$cli" corpus synth --out "$work/corpus" --clips 300 --speakers 4 --seed 1
[[ -f "$work/dataset/manifest.json" ]] || "$cli" dataset build --source "$work/corpus" --out "$work/dataset" --seed 1
resume=()
[[ -f "$work/run/checkpoint.safetensors" ]] && resume=(--resume)
"$cli" train --config assets/configs/demo.json --data "$work/dataset" --out "$work/run" --threads "$(nproc)" "${resume[@]}"
mkdir -p assets/models
cp "$work/run/model.safetensors" assets/models/demo.safetensors.tmp
mv assets/models/demo.safetensors.tmp assets/models/demo.safetensors
echo "demo model: assets/models/demo.safetensors ($(du -h assets/models/demo.safetensors | cut -f1)) in $(( $(date +%s) - start )) s"
