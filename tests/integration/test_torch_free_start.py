"""Generation and everything else but training run without libtorch: the CLI and the Python
module are not linked against it, generate, demo and the module's load_model/generate run on the
torch-free runtime (core/runtime), and libgesturegen_networks.so (and so libtorch) is opened only
for train, evaluate and bench (core/networks/networks_library.h). Checked with ldd, with the
dynamic loader's own log (LD_DEBUG=files) and with /proc/self/maps."""
import os
import subprocess
import sys
import unittest

import gesturegen
from gesturegen_testing import CLI, SOURCE_DIR, scratch, wobbling_dir_vecs, write_clip_json
from test_generate_cli import has_generator

PYTHON_MODULE_DIR = os.environ.get("PYTHONPATH", "").split(os.pathsep)[0]


def opened_libraries(*args):
    """The shared objects the dynamic loader opened while `gesturegen ARGS` ran, and its result."""
    env = dict(os.environ, LD_DEBUG="files")
    result = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, env=env)
    opened = [line.split("file=", 1)[1].split()[0] for line in result.stderr.splitlines() if "file=" in line]
    return opened, result


def torch_libraries(libraries):
    return [name for name in libraries if "libtorch" in name or "libc10" in name]


class Cli(unittest.TestCase):
    def test_the_cli_is_not_linked_against_libtorch(self):
        linked = subprocess.run(["ldd", str(CLI)], capture_output=True, text=True, check=True).stdout
        self.assertIn("libc.so", linked)  # ldd did list the libraries
        self.assertNotIn("libtorch", linked)
        self.assertNotIn("libc10", linked)

    def test_torch_free_subcommands_never_open_libtorch(self):
        folder = scratch(self)
        clip = write_clip_json(folder / "a.clip.json", wobbling_dir_vecs(40, seed=1))
        runs = {
            "--help": ["--help"],
            "metrics": ["metrics", "--generated", clip, "--reference", clip, "--json"],
            "figure": ["figure", "--clip", clip, "--out", folder / "strip.png"],
            "export-bvh": ["export-bvh", "--clip", clip, "--out", folder / "a.bvh"],
            "generate --help": ["generate", "--help"],
        }
        if (SOURCE_DIR / "assets" / "models" / "demo.safetensors").exists():
            runs["generate"] = ["generate", "--text", "hello there, look at this", "--out", folder / "g.clip.json"]
            runs["demo"] = ["demo", "--no-video", "--out", folder / "demo"]
            # demo's speech, recognised (no script), then aligned to the words recognised
            runs["transcribe"] = ["transcribe", "--audio", folder / "demo" / "demo.wav", "--out", folder / "w.json"]
            runs["transcribe --text"] = ["transcribe", "--audio", folder / "demo" / "demo.wav",
                                         "--text", folder / "w.json", "--out", folder / "a.json"]
        for name, args in runs.items():
            opened, result = opened_libraries(*args)
            self.assertEqual(result.returncode, 0, f"{name}: {result.stderr[-2000:]}")
            self.assertIn("libc.so.6", " ".join(opened), f"{name}: the loader's log was read")
            self.assertEqual(torch_libraries(opened), [], f"gesturegen {name} opened libtorch")

    def test_a_model_subcommand_opens_libtorch_through_the_networks_library(self):
        if not has_generator():
            self.skipTest("gesturegen was built without libtorch")
        opened, result = opened_libraries("bench", "--load-networks-only")
        self.assertEqual(result.returncode, 0, result.stderr[-2000:])
        self.assertTrue(any(name.endswith("libgesturegen_networks.so") for name in opened), opened)
        self.assertNotEqual(torch_libraries(opened), [])
        self.assertGreater(float(result.stdout), 0.0)  # the seconds the load took


class PythonModule(unittest.TestCase):
    def run_python(self, code):
        result = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True, env=os.environ)
        self.assertEqual(result.returncode, 0, result.stderr)
        return result.stdout.split()

    MAPPED_TORCH = ("any(('libtorch' in line or 'libc10' in line) for line in open('/proc/self/maps'))")

    def test_import_and_torch_free_calls_do_not_load_libtorch(self):
        clip = write_clip_json(scratch(self) / "a.clip.json", wobbling_dir_vecs(40, seed=2))
        code = ("import gesturegen\n"
                f"c = gesturegen.read_clip({str(clip)!r})\n"
                "gesturegen.metrics(c['dir_vecs'], c['dir_vecs'], [90.0])\n"
                f"print({self.MAPPED_TORCH})\n")
        self.assertEqual(self.run_python(code), ["False"])

    def test_generation_never_loads_libtorch(self):
        model = SOURCE_DIR / "assets" / "models" / "demo.safetensors"
        if not model.exists():
            self.skipTest("no bundled demo model")
        code = ("import gesturegen\n"
                f"m = gesturegen.load_model({str(model)!r})\n"
                "c = m.generate(text='hello there, look at this')\n"
                "print(c['dir_vecs'].shape[0] > 0)\n"
                f"print({self.MAPPED_TORCH})\n")
        self.assertEqual(self.run_python(code), ["True", "False"])

    def test_the_modules_are_not_linked_against_libtorch(self):
        # One module per CPython ABI (3.11 and 3.13, blender_addon/CMakeLists.txt).
        modules = sorted(f for f in os.listdir(PYTHON_MODULE_DIR) if f.startswith("gesturegen") and f.endswith(".so"))
        self.assertEqual([m.split(".")[1] for m in modules], ["cpython-311-x86_64-linux-gnu", "cpython-313-x86_64-linux-gnu"])
        for module in modules:
            linked = subprocess.run(["ldd", os.path.join(PYTHON_MODULE_DIR, module)], capture_output=True,
                                    text=True, check=True).stdout
            self.assertIn("libc.so", linked, module)
            self.assertNotIn("libtorch", linked, module)


if __name__ == "__main__":
    unittest.main()
