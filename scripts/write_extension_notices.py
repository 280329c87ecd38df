"""Writes the Blender extension's notices: the licence of everything it bundles that gesturegen
did not write.

usage: /usr/bin/python3 scripts/write_extension_notices.py ADDON_DIR [DEBIAN_PACKAGE...]

The libraries come from ADDON_DIR/gesturegen.libs/bundled.json (scripts/bundle_native_libraries.py:
Debian package name -> version); the extra DEBIAN_PACKAGEs are the data packages copied in whole
or in part (espeak-ng's voices, PocketSphinx's model). Each package's licence is its Debian
copyright file, copied to ADDON_DIR/licenses/PACKAGE.copyright (beside gesturegen's GPL-3 and
MiniLM's Apache-2.0); ADDON_DIR/NOTICES.txt lists them
with the licence names those files declare (Debian's machine-readable "License:" fields). A
package without a copyright file stops the packaging: a bundled library without its licence
must not ship.
"""
import json
import pathlib
import re
import subprocess
import sys

HEADER = """gesturegen for Blender: notices

gesturegen is free software under the GNU General Public License, version 3 or later
(SPDX GPL-3.0-or-later). The extension bundles the works below, each under its own licence,
whose full text is in licenses/. espeak-ng is GPL-3.0-or-later, which is why the extension as a
whole is GPL-3.0-or-later.

The MiniLM sentence encoder (assets/models/minilm) is sentence-transformers/all-MiniLM-L6-v2,
Apache-2.0, converted to float16 by gesturegen (docs/text_features.md). The demo model and the
default character are made by gesturegen's own scripts.

Bundled from Debian 12 (package, version: licences declared in its copyright file):
"""


def _version(package):
    return subprocess.run(["dpkg-query", "-W", "-f=${Version}", package], check=True,
                          capture_output=True, text=True).stdout


def _copyright(package):
    path = pathlib.Path("/usr/share/doc") / package / "copyright"
    if not path.is_file():
        raise SystemExit(f"write_extension_notices: {package}: no {path}; a bundled work needs its licence")
    return path.read_text(errors="replace")


def _licence_names(text):
    names = []
    for match in re.finditer(r"^License:\s*(\S.*)$", text, re.MULTILINE):
        name = match.group(1).strip()
        if name not in names:
            names.append(name)
    return names or ["see the copyright file"]


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__.split("\n\n")[1])
    addon = pathlib.Path(sys.argv[1])
    packages = json.loads((addon / "gesturegen.libs" / "bundled.json").read_text())
    for extra in sys.argv[2:]:
        packages[extra] = _version(extra)
    licenses = addon / "licenses"
    licenses.mkdir(exist_ok=True)
    lines = [HEADER]
    for package, version in sorted(packages.items()):
        text = _copyright(package)
        (licenses / f"{package}.copyright").write_text(text)
        lines.append(f"  {package} {version}: {', '.join(_licence_names(text))}\n")
    # gesturegen's own licence and MiniLM's, from Debian's copies of the standard texts.
    for name, text in (("gesturegen.GPL-3", "GPL-3"), ("minilm.Apache-2.0", "Apache-2.0")):
        (licenses / name).write_text((pathlib.Path("/usr/share/common-licenses") / text).read_text())
    (addon / "NOTICES.txt").write_text("".join(lines))
    print(f"write_extension_notices: {len(packages)} packages in {addon / 'NOTICES.txt'}")


if __name__ == "__main__":
    main()
