"""tests/blender/blender_harness.py leaves nothing in the temporary folder, whichever way a test
script ends (returns, raises, exits non-zero), in the bpy module and in the blender program:
the harness leaves through os._exit, which skips Python's finalizers, and runs that leaked their
folders once filled a CI machine's disk. Each case runs the harness with TMPDIR pointed at a
fresh empty folder and a script that fills TemporaryDirectory and mkdtemp folders, and checks
the folder is empty again and the exit status is the script's."""
import os
import pathlib
import shutil
import subprocess
import textwrap
import unittest

from gesturegen_testing import SOURCE_DIR, scratch

HARNESS = SOURCE_DIR / "tests" / "blender" / "blender_harness.py"
BPY_PYTHON = SOURCE_DIR / "tools" / "venvs" / "bpy45" / "bin" / "python"
BLENDER = shutil.which("blender")

SCRIPT = textwrap.dedent("""\
    import pathlib, sys, tempfile
    kept = tempfile.TemporaryDirectory(prefix="left-behind-")
    (pathlib.Path(kept.name) / "big.bin").write_bytes(bytes(1 << 20))
    (pathlib.Path(tempfile.mkdtemp(prefix="made-")) / "f.txt").write_text("x")
    ending = sys.argv[1]
    if ending == "raise":
        raise RuntimeError("the test failed")
    if ending == "exit3":
        raise SystemExit(3)
""")


class HarnessLeavesNoTemporaryFiles(unittest.TestCase):
    def run_harness(self, command, ending):
        folder = scratch(self)
        script = folder / "script.py"
        script.write_text(SCRIPT)
        temporary = folder / "tmp"
        temporary.mkdir()
        environment = dict(os.environ, TMPDIR=str(temporary))
        result = subprocess.run([*command, str(script), ending], env=environment,
                                capture_output=True, text=True, timeout=300)
        left = sorted(str(p.relative_to(temporary)) for p in temporary.rglob("*"))
        return result, left

    def check_every_ending(self, command):
        for ending, status in (("return", 0), ("raise", 1), ("exit3", 3)):
            with self.subTest(ending=ending):
                result, left = self.run_harness(command, ending)
                self.assertEqual(result.returncode, status, result.stdout + result.stderr)
                self.assertEqual(left, [], f"the harness left files in TMPDIR after '{ending}'")

    def test_bpy_module(self):
        self.assertTrue(BPY_PYTHON.exists(), f"no {BPY_PYTHON}: run scripts/setup.sh")
        self.check_every_ending([str(BPY_PYTHON), str(HARNESS)])

    @unittest.skipUnless(BLENDER, "Debian's blender is not installed")
    def test_blender_program(self):
        # The program's own session folder (blender_XXXX) lies in the TMPDIR it started with.
        self.check_every_ending([BLENDER, "-b", "--factory-startup", "--python-exit-code", "1",
                                 "--python", str(HARNESS), "--"])


if __name__ == "__main__":
    unittest.main()
