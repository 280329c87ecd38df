#!/usr/bin/env bash
# CPython 3.13's C headers (Blender 5.1+'s Python), called by scripts/setup.sh, for the second
# build of the gesturegen module (blender_addon/CMakeLists.txt). Debian 12 has no Python 3.13, so
# the headers come from Debian 13's libpython3.13-dev, downloaded with a private apt
# configuration (the host's sources and package state stay untouched) and unpacked, not
# installed, into tools/python3.13 (git-ignored):
#   tools/python3.13/include/python3.13/                    Python.h and the rest
#   tools/python3.13/include/x86_64-linux-gnu/python3.13/   pyconfig.h for x86-64
# An extension module links no libpython: the headers are all the build needs.
# Idempotent: nothing is done while tools/python3.13/SOURCE names an unpacked package.
set -euo pipefail
cd "$(dirname "$0")/.."

out=tools/python3.13
if [[ -f $out/SOURCE && -f $out/include/python3.13/Python.h ]]; then
  echo "setup: Python 3.13 headers present ($out: $(cat "$out/SOURCE"))"
  exit 0
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work"/{lists/partial,cache/archives/partial,etc/apt.conf.d,etc/preferences.d,deb}
echo "deb [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://deb.debian.org/debian trixie main" \
  > "$work/etc/sources.list"
apt_private=(-o "Dir::Etc=$work/etc" -o "Dir::Etc::sourcelist=$work/etc/sources.list" -o "Dir::Etc::sourceparts=-"
             -o "Dir::State::Lists=$work/lists" -o "Dir::Cache=$work/cache" -o "Dir::State::status=/dev/null"
             -o "APT::Sandbox::User=root")
echo "setup: fetching Debian 13's libpython3.13-dev for the Python 3.13 headers"
apt-get "${apt_private[@]}" -q update >/dev/null
(cd "$work/deb" && apt-get "${apt_private[@]}" -q download libpython3.13-dev >/dev/null)
deb=("$work"/deb/libpython3.13-dev_*.deb)
dpkg-deb -x "${deb[0]}" "$work/unpacked"

staging="$out.tmp.$$"
rm -rf "$staging"
mkdir -p "$staging/include/x86_64-linux-gnu"
cp -r "$work/unpacked/usr/include/python3.13" "$staging/include/"
cp -r "$work/unpacked/usr/include/x86_64-linux-gnu/python3.13" "$staging/include/x86_64-linux-gnu/"
basename "${deb[0]}" > "$staging/SOURCE"
rm -rf "$out"
mv "$staging" "$out"   # a half-unpacked folder never looks complete
echo "setup: Python 3.13 headers in $out ($(cat "$out/SOURCE"))"
