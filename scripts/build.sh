#!/usr/bin/env bash
# Set-up (when something is missing) and build into build/ at the repo root.
#   build/bin/gesturegen        the CLI
#   build/python/gesturegen*.so the Python module (for /usr/bin/python3, Blender's Python)
set -euo pipefail
cd "$(dirname "$0")/.."

all_venvs_made() {  # each pinned requirements file has its venv, made from that very file
  local requirements
  for requirements in tools/requirements/*.txt; do
    cmp -s "$requirements" "tools/venvs/$(basename "$requirements" .txt)/requirements.txt" || return 1
  done
}

if ! command -v cmake >/dev/null || ! dpkg-query -W libtorch-dev libopenblas-dev libgloo-dev libutf8proc-dev libpocketsphinx-dev pocketsphinx-en-us flite >/dev/null 2>&1 \
   || ! command -v blender >/dev/null || [[ ! -f tools/node_modules/gltf-validator/package.json ]] \
   || ! all_venvs_made || [[ ! -f tools/python3.13/SOURCE ]]; then
  scripts/setup.sh
elif [[ ! -f tools/models/minilm/SOURCE ]]; then
  scripts/setup_minilm.sh   # the MiniLM weights alone (a checkout made before they were part of set-up)
fi

jobs=${GESTUREGEN_JOBS:-$(nproc)}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3
cmake --build build -j "$jobs"
