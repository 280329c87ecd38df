#!/usr/bin/env bash
# The main job on the bundled defaults, after set-up and build: a sentence spoken by the
# built-in voice → gestures from the bundled demo model → the default character →
# out/demo/demo.glb, demo.bvh, demo.wav and (with Blender) demo.mp4.
# Extra arguments go to `gesturegen demo` (e.g. --text "Hello there" or --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
out=out/demo
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do [[ ${args[i]} == --out ]] && out=${args[i+1]}; done
build/bin/gesturegen demo --out "$out" "$@"
echo "demo: files are in $out/"
ls -l "$out"
