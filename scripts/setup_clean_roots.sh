#!/usr/bin/env bash
# Makes the clean roots the clean-root test tier runs in: minimal Debian root file systems holding
# Python, Blender's own X11/GL client libraries and Blender's bpy module from PyPI, and none of the
# project's Debian packages (scripts/setup.sh installs those on the host), so a test inside finds
# out what a user's bare machine lacks. One root per pinned requirements file:
#   tools/clean_root_requirements/debianNN-NAME.txt -> tools/clean_roots/debianNN-NAME (git-ignored),
# Debian 12 (bookworm) for debian12-*, 13 (trixie) for debian13-*, bpy in the venv /opt/bpy.
# Idempotent and non-interactive: a root is remade only when its requirements file or the package
# list below changed (the copy kept in ROOT/opt/bpy/requirements.txt differs) or it is incomplete.
# Run commands inside with scripts/in_clean_root.sh. Needs root (debootstrap, chroot).
set -euo pipefail
cd "$(dirname "$0")/.."

if [[ $(id -u) -ne 0 ]]; then
  echo "setup: skipping the clean roots (tools/clean_roots): debootstrap and chroot need root"
  exit 0
fi

mirror=http://deb.debian.org/debian
# python3-venv for /opt/bpy; ca-certificates for pip; the rest are the libraries bpy's wheel
# links against and does not bundle (present on any desktop, absent from a minbase root).
packages=(
  python3 python3-venv ca-certificates
  libx11-6 libxrender1 libxxf86vm1 libxfixes3 libxi6 libxkbcommon0 libsm6 libgl1 libegl1
  libgomp1 libwayland-client0 libxext6
)
roots=tools/clean_roots
mkdir -p "$roots"

command -v debootstrap >/dev/null || { echo "setup: no debootstrap: scripts/setup.sh installs it" >&2; exit 1; }

# rm -rf through a bind mount left by a crashed run would delete host files: refuse instead.
remove_tree() {
  local path
  path=$(realpath -m "$1")
  if awk -v p="$path" '$2 == p || index($2, p "/") == 1 { found = 1 } END { exit !found }' /proc/mounts; then
    echo "setup: something is still mounted under $path; unmount it first" >&2
    exit 1
  fi
  rm -rf "$path"
}

# One debootstrap per suite, copied for each bpy version on it: the download and the install
# (minutes) happen once, a copy takes seconds. Everything is built under a hidden .NAME.tmp and
# renamed when complete, so an interrupted run never leaves a root that looks finished.
make_base() { # make_base SUITE; sets $base and $recipe
  local suite=$1 log started=$SECONDS
  base=$roots/.base-$suite
  recipe="debootstrap --variant=minbase --include=$(IFS=,; echo "${packages[*]}") $suite $mirror"
  recipe+=" && ln -s ../proc/self/mounts /etc/mtab"
  [[ -f "$base/etc/clean_root_base" && "$(cat "$base/etc/clean_root_base")" == "$recipe" ]] && return
  echo "setup: making $base with $recipe"
  remove_tree "$roots/.base-$suite.tmp"
  log=$roots/.base-$suite.log
  if ! debootstrap --variant=minbase --include="$(IFS=,; echo "${packages[*]}")" \
    "$suite" "$roots/.base-$suite.tmp" "$mirror" >"$log" 2>&1; then
    tail -n 20 "$log" >&2
    echo "setup: debootstrap failed (the whole log: $log)" >&2
    exit 1
  fi
  chroot "$roots/.base-$suite.tmp" apt-get clean # the .debs debootstrap leaves behind
  # Any booted Debian has /etc/mtab; minbase lacks it, and Blender warns on every start without it.
  ln -s ../proc/self/mounts "$roots/.base-$suite.tmp/etc/mtab"
  echo "$recipe" >"$roots/.base-$suite.tmp/etc/clean_root_base"
  remove_tree "$base"
  mv "$roots/.base-$suite.tmp" "$base"
  rm -f "$log"
  echo "setup: made $base in $((SECONDS - started)) s ($(du -sh "$base" | cut -f1))"
}

# pip inside reaches PyPI as pip here does: same configuration, same CA bundle, same resolver.
copy_in() { # copy_in ROOT HOST_FILE
  [[ -f "$2" ]] || return 0
  rm -f "$1$2" # never write through a symlink the root may have there
  mkdir -p "$(dirname "$1$2")"
  cp -L "$2" "$1$2"
}

check() { # check ROOT: prints bpy's version, fails if bpy does not import
  scripts/in_clean_root.sh "$1" -- /opt/bpy/bin/python -c "import bpy; print(bpy.app.version_string)"
}

made=()
for requirements in tools/clean_root_requirements/*.txt; do
  name=$(basename "$requirements" .txt)
  case "$name" in
    debian12-*) suite=bookworm ;;
    debian13-*) suite=trixie ;;
    *) echo "setup: $requirements: the name must start with debian12- or debian13-" >&2; exit 1 ;;
  esac
  make_base "$suite"
  root=$roots/$name
  # The stamp holds the recipe of the base too, so a changed package list remakes the roots.
  stamp=$(cat "$requirements"; echo "# root: $recipe")
  if [[ -x "$root/opt/bpy/bin/python" && "$(cat "$root/opt/bpy/requirements.txt" 2>/dev/null)" == "$stamp" ]]; then
    made+=("$root")
    continue
  fi
  echo "setup: making $root from $requirements"
  started=$SECONDS
  tmp=$roots/.$name.tmp
  remove_tree "$tmp"
  cp -a "$base" "$tmp"
  for file in /etc/pip.conf /etc/resolv.conf ${PIP_CERT:+"$PIP_CERT"}; do
    copy_in "$tmp" "$file"
  done
  scripts/in_clean_root.sh "$tmp" -- python3 -m venv /opt/bpy
  pip_env=()
  if [[ -n "${PIP_DEFAULT_TIMEOUT:-}" ]]; then
    pip_env+=(--env "PIP_DEFAULT_TIMEOUT=$PIP_DEFAULT_TIMEOUT")
  fi
  # No cache: it would add the wheels' size to the root. The file comes on stdin, not bound in.
  scripts/in_clean_root.sh "$tmp" "${pip_env[@]}" -- /opt/bpy/bin/python -m pip install --quiet \
    --no-cache-dir --disable-pip-version-check --no-deps -r /dev/stdin <"$requirements"
  check "$tmp" >/dev/null
  printf '%s\n' "$stamp" >"$tmp/opt/bpy/requirements.txt"
  remove_tree "$root"
  mv "$tmp" "$root"
  echo "setup: made $root in $((SECONDS - started)) s"
  made+=("$root")
done

for root in "${made[@]}"; do
  echo "setup: $root: bpy $(check "$root"), $(du -sh "$root" | cut -f1)"
done
echo "setup: clean roots done"
