#!/usr/bin/env bash
# Packages the Blender add-on as one self-contained zip for x86-64 Linux, installable in every
# supported Blender: an add-on for 3.4 (Preferences > Add-ons > Install..., which reads bl_info)
# and an extension for 4.2+ (Get Extensions > Install from Disk..., which reads
# blender_manifest.toml). It needs nothing on the machine but Blender (docs/blender_addon.md):
#   gesturegen_blender/                      the add-on (blender_addon/gesturegen_blender: *.py, the manifest)
#   gesturegen_blender/gesturegen.cpython-311-*.so   the compiled module for Blender 4.2–5.0 (and 3.4)
#   gesturegen_blender/gesturegen.cpython-313-*.so   the same module for Blender 5.1+
#   gesturegen_blender/gesturegen.libs/      the shared libraries both need that glibc, libstdc++
#                                            and X11 do not provide (scripts/bundle_native_libraries.py)
#   gesturegen_blender/assets/speech/        espeak-ng's data (English voices) and PocketSphinx's
#                                            US-English model, which those libraries read
#   gesturegen_blender/assets/rigs/default.glb the default character, when it has been made
#   gesturegen_blender/assets/models/demo*   the demo model, when it exists
#   gesturegen_blender/assets/models/minilm/ the MiniLM text encoder in float16 (45 MB), when
#                                            scripts/setup.sh installed it (docs/text_features.md)
#   gesturegen_blender/NOTICES.txt, licenses/ the licence of everything bundled
# usage: scripts/package_addon.sh [BUILD_DIR (default build)] [OUT_ZIP (default dist/gesturegen_blender.zip)]
# Both modules generate on gesturegen's torch-free runtime: no libtorch goes in.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
out="$(realpath -m "${2:-$repo/dist/gesturegen_blender.zip}")"

modules=("$build"/python/gesturegen.cpython-311-x86_64-linux-gnu.so "$build"/python/gesturegen.cpython-313-x86_64-linux-gnu.so)
for module in "${modules[@]}"; do
  if [ ! -f "$module" ]; then
    echo "package_addon: no compiled module $module" >&2
    echo "  build it: cmake --build $build --target gesturegen_python gesturegen_python313 (scripts/setup.sh fetches the 3.13 headers)" >&2
    exit 2
  fi
done
packaging_python="$repo/tools/venvs/packaging/bin/python"
if [ ! -x "$packaging_python" ]; then
  echo "package_addon: no $packaging_python (auditwheel, patchelf): run scripts/setup.sh" >&2
  exit 2
fi

staging="$(mktemp -d)"
trap 'rm -rf "$staging"' EXIT
addon="$staging/gesturegen_blender"
mkdir -p "$addon"
cp "$repo"/blender_addon/gesturegen_blender/*.py "$repo/blender_addon/gesturegen_blender/blender_manifest.toml" "$addon/"
"$packaging_python" "$repo/scripts/bundle_native_libraries.py" "$addon" "${modules[@]}"

# The data the bundled espeak-ng and PocketSphinx read; native.py points them here. espeak-ng's
# English voices only (its phoneme tables, en_dict and the voice files: 2 MB of 13).
speech="$addon/assets/speech"
espeak_data=/usr/lib/x86_64-linux-gnu/espeak-ng-data
mkdir -p "$speech/espeak-ng-data"
cp -r "$espeak_data"/{phondata,phonindex,phontab,intonations,en_dict,lang,voices} "$speech/espeak-ng-data/"
sphinx_model="$(pkg-config --variable=modeldir pocketsphinx)/en-us"
mkdir -p "$speech/pocketsphinx"
cp -r "$sphinx_model"/{en-us,cmudict-en-us.dict,en-us.lm.bin} "$speech/pocketsphinx/"
/usr/bin/python3 "$repo/scripts/write_extension_notices.py" "$addon" espeak-ng-data pocketsphinx-en-us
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
