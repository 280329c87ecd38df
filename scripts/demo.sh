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
given_out=false
for ((i = 0; i < ${#args[@]}; ++i)); do
  [[ ${args[i]} == --out ]] && out=${args[i+1]} && given_out=true
done
# `gesturegen demo` takes --out once: add the default only when the caller gave none.
$given_out || set -- --out "$out" "$@"
build/bin/gesturegen demo "$@"
echo "demo: files are in $out/"
ls -l "$out"
