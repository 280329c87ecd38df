"""Makes compiled gesturegen modules self-contained inside the Blender extension's folder.

usage: tools/venvs/packaging/bin/python scripts/bundle_native_libraries.py ADDON_DIR MODULE.so...

Each module links shared libraries of Debian 12 (libsndfile, espeak-ng, PocketSphinx, FFTW,
OpenBLAS and what they need in turn) that a machine with only Blender does not have. auditwheel,
the tool PyPI's own binary wheels are made with, does the work: it copies every library a module
needs that is not in the manylinux set every Linux desktop has (glibc, libstdc++, libgcc_s, X11,
GL), renames each copy with a hash of its contents (a library of the same name that Blender
already loaded can never be taken for ours), and points the module at the copies with a
relative RPATH ($ORIGIN/gesturegen.libs). auditwheel works on wheels, so each module goes into a
throwaway wheel and comes back out; the extension does not ship wheels.

Written into ADDON_DIR:
  gesturegen.cpython-3XX-x86_64-linux-gnu.so   each module, patched
  gesturegen.libs/                             the libraries, one copy shared by the modules
                                               (the same library gets the same hashed name)
  gesturegen.libs/bundled.json                 which Debian package each copy came from, read
                                               from the software bill of materials auditwheel
                                               writes, for the notices file (package_addon.sh)
"""
import base64
import hashlib
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import zipfile

LIBS = "gesturegen.libs"
DIST_INFO = "gesturegen-0.0.0.dist-info"


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def _python_tag(module):
    """cp311 from gesturegen.cpython-311-x86_64-linux-gnu.so."""
    parts = module.name.split(".")
    if len(parts) != 3 or not parts[1].startswith("cpython-"):
        raise SystemExit(f"bundle_native_libraries: {module}: not a CPython extension module name "
                         "(gesturegen.cpython-3XX-x86_64-linux-gnu.so)")
    return "cp" + parts[1].split("-")[1]


def _wheel_around(module, folder):
    """A minimal wheel holding only the module: what auditwheel needs to read and repair it."""
    tag = _python_tag(module)
    wheel = folder / f"gesturegen-0.0.0-{tag}-{tag}-linux_x86_64.whl"
    files = {
        module.name: module.read_bytes(),
        f"{DIST_INFO}/METADATA": b"Metadata-Version: 2.1\nName: gesturegen\nVersion: 0.0.0\n",
        f"{DIST_INFO}/WHEEL": (f"Wheel-Version: 1.0\nGenerator: gesturegen\nRoot-Is-Purelib: false\n"
                               f"Tag: {tag}-{tag}-linux_x86_64\n").encode(),
    }
    with zipfile.ZipFile(wheel, "w", zipfile.ZIP_DEFLATED) as archive:
        for name, data in files.items():
            info = zipfile.ZipInfo(name)
            info.external_attr = 0o755 << 16  # the module stays executable, as the linker made it
            archive.writestr(info, data, zipfile.ZIP_DEFLATED)
        lines = [_record_line(name, data) for name, data in files.items()] + [f"{DIST_INFO}/RECORD,,"]
        archive.writestr(f"{DIST_INFO}/RECORD", "\n".join(lines) + "\n")
    return wheel


def _repair(wheel, folder):
    """auditwheel repair: the patched module and its libraries, in a new wheel."""
    tools = pathlib.Path(sys.executable).parent  # auditwheel runs patchelf from the same venv
    env = dict(os.environ, PATH=f"{tools}{os.pathsep}{os.environ.get('PATH', '')}")
    out = folder / "repaired"
    # Stored, not deflated: the wheel is unpacked at once and the zip compresses the files.
    subprocess.run([str(tools / "auditwheel"), "repair", "--plat", "auto", "--zip-compression-level", "0",
                    "--wheel-dir", str(out), str(wheel)], check=True, env=env, stdout=subprocess.DEVNULL)
    repaired = list(out.glob("*.whl"))
    if len(repaired) != 1:
        raise SystemExit(f"bundle_native_libraries: auditwheel wrote {len(repaired)} wheels for {wheel.name}")
    return repaired[0]


def _debian_packages(archive):
    """The Debian packages (name, version) the wheel's libraries came from, from auditwheel's SBOM."""
    sboms = [name for name in archive.namelist() if name.endswith(".cdx.json")]
    packages = {}
    for name in sboms:
        for component in json.loads(archive.read(name)).get("components", []):
            if component.get("purl", "").startswith("pkg:deb/"):
                packages[component["name"]] = component["version"]
    return packages


def _unpack(repaired, addon):
    """The module and its libraries into ADDON_DIR; a library already there must be the same bytes."""
    with zipfile.ZipFile(repaired) as archive:
        for info in archive.infolist():
            if info.is_dir() or info.filename.startswith(DIST_INFO):
                continue
            if not (info.filename.startswith(LIBS + "/") or "/" not in info.filename):
                raise SystemExit(f"bundle_native_libraries: unexpected {info.filename} in {repaired.name}")
            target = addon / info.filename
            data = archive.read(info)
            if target.exists() and info.filename.startswith(LIBS + "/"):
                if target.read_bytes() != data:
                    raise SystemExit(f"bundle_native_libraries: two different {info.filename} for two modules")
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
            target.chmod(0o755)
        return _debian_packages(archive)


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__.split("\n\n")[1])
    addon = pathlib.Path(sys.argv[1])
    modules = [pathlib.Path(path) for path in sys.argv[2:]]
    packages = {}
    with tempfile.TemporaryDirectory() as scratch:
        for module in modules:
            folder = pathlib.Path(tempfile.mkdtemp(dir=scratch))
            packages.update(_unpack(_repair(_wheel_around(module, folder), folder), addon))
    (addon / LIBS).mkdir(exist_ok=True)
    (addon / LIBS / "bundled.json").write_text(json.dumps(dict(sorted(packages.items())), indent=1) + "\n")
    print(f"bundle_native_libraries: {len(modules)} modules, {len(list((addon / LIBS).glob('*.so*')))} "
          f"libraries from {len(packages)} Debian packages")


if __name__ == "__main__":
    main()
