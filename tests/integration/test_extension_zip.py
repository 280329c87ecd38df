"""What is inside the Blender extension zip (scripts/package_addon.sh; ctest's fixture
addon.package makes it, $GESTUREGEN_ADDON_ZIP): a manifest Blender 4.2+ accepts, a module for each
CPython ABI Blender ships, every library those need bundled beside them behind a relative RPATH,
the data the bundled libraries read, the licence of everything bundled, and a size under the
150 MB the project allows. The clean-root tier (tests/clean_root) installs it where nothing else
is; this test reads it where it is made, and reports the glibc and libstdc++ it asks for."""
import ast
import json
import os
import pathlib
import re
import subprocess
import tempfile
import tomllib
import unittest
import zipfile

ZIP = pathlib.Path(os.environ.get("GESTUREGEN_ADDON_ZIP", ""))
PACKAGE = "gesturegen_blender"
ABIS = ("cpython-311", "cpython-313")  # Blender 4.2–5.0 and 5.1+
LIBS = "gesturegen.libs"
MAX_ZIP_BYTES = 150 * 1024 * 1024
# What every Linux desktop that runs Blender has, so the zip does not carry it: glibc's
# libraries, GCC's C++ runtime, and X11 (Blender itself needs libX11).
SYSTEM_LIBRARIES = re.compile(r"^(libc|libm|libdl|librt|libpthread|libresolv|libutil|ld-linux-x86-64)\.so\.\d+$"
                              r"|^(libstdc\+\+\.so\.6|libgcc_s\.so\.1|libX11\.so\.6)$")
# The newest symbol versions the zip may ask of the system (docs/blender_addon.md, "Requirements"):
# glibc 2.34 (Debian 12 has 2.36, Ubuntu 22.04 2.35) and GCC 11's libstdc++.
GLIBC_FLOOR = (2, 34)
GLIBCXX_FLOOR = (3, 4, 29)


def version_tuple(text):
    return tuple(int(part) for part in text.split("."))


def dynamic_section(path):
    """(NEEDED sonames, RPATH/RUNPATH entries) read with binutils' readelf."""
    out = subprocess.run(["readelf", "-d", str(path)], check=True, capture_output=True, text=True).stdout
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[(.+)\]", out)
    paths = re.findall(r"\((?:RPATH|RUNPATH)\)\s+Library r(?:un)?path: \[(.+)\]", out)
    return needed, paths


def symbol_versions(path):
    """The versions of the dynamic symbols the file takes from others (objdump -T's UND rows)."""
    out = subprocess.run(["objdump", "-T", str(path)], check=True, capture_output=True, text=True).stdout
    return set(re.findall(r"\*UND\*\s+\S+\s+\(?((?:GLIBC|GLIBCXX|CXXABI)_[0-9.]+)\)?", out))


@unittest.skipUnless(ZIP.is_file(), f"no extension zip ({ZIP}): ctest's fixture addon.package makes it")
class ExtensionZip(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._tmp = tempfile.TemporaryDirectory(prefix="gesturegen-zip-")
        with zipfile.ZipFile(ZIP) as archive:
            cls.names = archive.namelist()
            archive.extractall(cls._tmp.name)
        cls.addon = pathlib.Path(cls._tmp.name) / PACKAGE

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    def test_manifest_follows_blender_4_2_schema(self):
        with open(self.addon / "blender_manifest.toml", "rb") as file:
            manifest = tomllib.load(file)
        for key in ("schema_version", "id", "version", "name", "tagline", "maintainer", "type",
                    "blender_version_min", "license"):
            self.assertIn(key, manifest, f"blender_manifest.toml: {key} is required")
        self.assertEqual(manifest["schema_version"], "1.0.0")
        self.assertEqual(manifest["id"], PACKAGE, "the id is the zip's top folder")
        self.assertEqual(manifest["type"], "add-on")
        self.assertRegex(manifest["version"], r"^\d+\.\d+\.\d+$")
        self.assertRegex(manifest["blender_version_min"], r"^\d+\.\d+\.\d+$")
        self.assertGreaterEqual(version_tuple(manifest["blender_version_min"]), (4, 2, 0))
        # Blender refuses a tagline over 64 characters or ending in punctuation.
        self.assertLessEqual(len(manifest["tagline"]), 64)
        self.assertNotRegex(manifest["tagline"], r"[.!?,;:]$")
        self.assertEqual(manifest["license"], ["SPDX:GPL-3.0-or-later"], "espeak-ng (GPL-3.0) is bundled")
        self.assertEqual(manifest["platforms"], ["linux-x64"], "the zip carries x86-64 Linux binaries")
        for name, reason in manifest.get("permissions", {}).items():
            self.assertIn(name, ("files", "network", "clipboard", "camera", "microphone"))
            self.assertIsInstance(reason, str)
        # Blender 3.4 reads bl_info instead: the two must name the same version.
        source = (self.addon / "__init__.py").read_text()
        bl_info = next(ast.literal_eval(node.value) for node in ast.parse(source).body
                       if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "bl_info")
        self.assertEqual(".".join(map(str, bl_info["version"])), manifest["version"])

    def test_one_module_per_cpython_abi(self):
        for abi in ABIS:
            self.assertTrue((self.addon / f"gesturegen.{abi}-x86_64-linux-gnu.so").is_file(), abi)

    def test_every_library_is_bundled_or_part_of_every_desktop(self):
        binaries = sorted(self.addon.glob("gesturegen.cpython-*.so")) + sorted((self.addon / LIBS).glob("*.so*"))
        bundled = {path.name for path in (self.addon / LIBS).glob("*.so*")}
        self.assertGreater(len(bundled), 5)
        for binary in binaries:
            needed, paths = dynamic_section(binary)
            for soname in needed:
                self.assertTrue(soname in bundled or SYSTEM_LIBRARIES.match(soname),
                                f"{binary.name} needs {soname}, neither bundled nor a system library")
            if any(soname in bundled for soname in needed):
                origin = "$ORIGIN/" + LIBS if binary.parent == self.addon else "$ORIGIN"
                self.assertIn(origin, ":".join(paths).split(":"), f"{binary.name}: {paths}")
            self.assertFalse([p for p in ":".join(paths).split(":") if p and not p.startswith("$ORIGIN")],
                             f"{binary.name} looks outside the zip: {paths}")
        self.assertFalse([name for name in bundled if "torch" in name], "generation loads no libtorch")

    def test_asks_glibc_and_libstdcxx_no_newer_than_the_floor(self):
        versions = set()
        for binary in list(self.addon.glob("gesturegen.cpython-*.so")) + list((self.addon / LIBS).glob("*.so*")):
            versions |= symbol_versions(binary)
        glibc = max(version_tuple(v.split("_")[1]) for v in versions if v.startswith("GLIBC_"))
        glibcxx = max(version_tuple(v.split("_")[1]) for v in versions if v.startswith("GLIBCXX_"))
        print(f"extension zip: newest GLIBC_{'.'.join(map(str, glibc))}, GLIBCXX_{'.'.join(map(str, glibcxx))}")
        self.assertLessEqual(glibc, GLIBC_FLOOR)
        self.assertLessEqual(glibcxx, GLIBCXX_FLOOR)

    def test_the_data_the_bundled_libraries_read(self):
        speech = self.addon / "assets" / "speech"
        for needed in ("espeak-ng-data/phontab", "espeak-ng-data/en_dict", "espeak-ng-data/lang/gmw/en-US",
                       "pocketsphinx/en-us/mdef", "pocketsphinx/cmudict-en-us.dict", "pocketsphinx/en-us.lm.bin"):
            self.assertTrue((speech / needed).is_file(), needed)
        self.assertTrue((self.addon / "assets" / "models" / "minilm" / "minilm-f16.safetensors").is_file())

    def test_each_bundled_package_has_its_licence(self):
        packages = json.loads((self.addon / LIBS / "bundled.json").read_text())
        self.assertIn("libespeak-ng1", packages)
        notices = (self.addon / "NOTICES.txt").read_text()
        for package in [*packages, "espeak-ng-data", "pocketsphinx-en-us"]:
            self.assertTrue((self.addon / "licenses" / f"{package}.copyright").is_file(), package)
            self.assertIn(package, notices)
        self.assertIn("GPL-3.0-or-later", notices)
        self.assertIn("GNU GENERAL PUBLIC LICENSE", (self.addon / "licenses" / "gesturegen.GPL-3").read_text())

    def test_size_under_150_mb(self):
        size = ZIP.stat().st_size
        print(f"extension zip: {size / 1e6:.1f} MB ({size} bytes), {len(self.names)} entries")
        self.assertLess(size, MAX_ZIP_BYTES)


if __name__ == "__main__":
    unittest.main()
