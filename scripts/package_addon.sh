#!/usr/bin/env bash
# Packages the Blender add-on as one installable zip for every supported Blender: an add-on for
# 3.4 (Preferences > Add-ons > Install..., which reads bl_info) and an extension for 4.2+ (Get
# Extensions > Install from Disk..., which reads blender_manifest.toml):
#   gesturegen_blender/            the add-on (blender_addon/gesturegen_blender: *.py, the manifest)
#   gesturegen_blender/gesturegen*.so          the compiled module from BUILD_DIR/python
#   gesturegen_blender/assets/rigs/default.glb the default character, when it has been made
#   gesturegen_blender/assets/models/demo*     the demo model, when it exists
#   gesturegen_blender/assets/models/minilm/   the MiniLM text encoder in float16 (45 MB), when
#                                              scripts/setup.sh installed it (docs/text_features.md)
# usage: scripts/package_addon.sh [BUILD_DIR (default build)] [OUT_ZIP (default dist/gesturegen_blender.zip)]
# The module is built for /usr/bin/python3 (3.11, Blender's Python on Debian 12) and generates on
# gesturegen's torch-free runtime: no libtorch goes in. It links the system's shared libraries
# (libsndfile, libsamplerate, libfftw3, libespeak-ng): the zip installs on machines with those
# packages (scripts/setup.sh).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
out="$(realpath -m "${2:-$repo/dist/gesturegen_blender.zip}")"

shopt -s nullglob
modules=("$build"/python/gesturegen*.so)
shopt -u nullglob
if [ "${#modules[@]}" -ne 1 ]; then
  echo "package_addon: expected one compiled module $build/python/gesturegen*.so, found ${#modules[@]}" >&2
  echo "  build it: cmake --build $build --target gesturegen_python" >&2
  exit 2
fi

staging="$(mktemp -d)"
trap 'rm -rf "$staging"' EXIT
addon="$staging/gesturegen_blender"
mkdir -p "$addon"
cp "$repo"/blender_addon/gesturegen_blender/*.py "$repo/blender_addon/gesturegen_blender/blender_manifest.toml" "$addon/"
cp "${modules[0]}" "$addon/"
if [ -f "$repo/assets/rigs/default.glb" ]; then
  mkdir -p "$addon/assets/rigs"
  cp "$repo/assets/rigs/default.glb" "$addon/assets/rigs/"
else
  echo "package_addon: no assets/rigs/default.glb (gesturegen rig make-default); packaging without the default character" >&2
fi
shopt -s nullglob
demo=("$repo"/assets/models/demo*)   # only the demo model: other checkpoints can be large
shopt -u nullglob
if [ "${#demo[@]}" -gt 0 ]; then
  mkdir -p "$addon/assets/models"
  cp -r "${demo[@]}" "$addon/assets/models/"
else
  echo "package_addon: no assets/models/demo* (demo model); packaging without it" >&2
fi

# The MiniLM weights: the module looks for them in assets/models/minilm beside itself. float16
# halves the zip; its embeddings stay within a cosine of 0.999 of the reference (unit test
# MiniLmReference.Float16EmbeddingsMatchWithinCosine0_999).
if [ -f "$repo/tools/models/minilm/minilm-f16.safetensors" ]; then
  mkdir -p "$addon/assets/models/minilm"
  cp "$repo/tools/models/minilm/minilm-f16.safetensors" "$addon/assets/models/minilm/"
else
  echo "package_addon: no tools/models/minilm/minilm-f16.safetensors (scripts/setup.sh); packaging without MiniLM:" \
       "models that need it will refuse to run" >&2
fi

mkdir -p "$(dirname "$out")"
tmp="$out.tmp.$$"
(cd "$staging" && /usr/bin/python3 -m zipfile -c "$tmp" gesturegen_blender)
mv -f "$tmp" "$out"   # atomic: a reader never sees half a zip
echo "package_addon: wrote $out ($(du -h "$out" | cut -f1))"
