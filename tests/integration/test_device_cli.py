"""--device on train, generate, evaluate and bench: cpu is the default bit for bit; cuda runs
where libtorch has a GPU and is refused with the option named where it has none; other names are
refused. generate runs on the torch-free runtime, on the CPU: it takes cpu and refuses the rest."""
import json
import unittest

from gesturegen_testing import SOURCE_DIR, run_cli, scratch


class DeviceOption(unittest.TestCase):
    def setUp(self):
        self.dir = scratch(self)

    def test_generate_on_cpu_is_the_default(self):
        default = run_cli("generate", "--text", "hello there, look at this", "--out", self.dir / "a.clip.json")
        explicit = run_cli("generate", "--text", "hello there, look at this", "--out", self.dir / "b.clip.json",
                           "--device", "cpu")
        self.assertIn("frames", default.stdout + explicit.stdout)
        a = json.loads((self.dir / "a.clip.json").read_text())["dir_vecs"]
        b = json.loads((self.dir / "b.clip.json").read_text())["dir_vecs"]
        self.assertEqual(a, b)

    def test_cuda_runs_or_is_refused_naming_the_option(self):
        run_cli("corpus", "synth", "--out", self.dir / "corpus", "--clips", 2, "--seed", 5)
        run_cli("dataset", "build", "--source", self.dir / "corpus", "--out", self.dir / "ds", "--val", 0.5, "--test", 0)
        config = json.loads((SOURCE_DIR / "assets" / "configs" / "tiny.json").read_text())
        config["training"].update(pose_ae_epochs=1, gan_epochs=1)
        (self.dir / "tiny.json").write_text(json.dumps(config))
        r = run_cli("train", "--config", self.dir / "tiny.json", "--data", self.dir / "ds", "--out", self.dir / "run",
                    "--device", "cuda", check=False)
        if r.returncode == 0:  # a CUDA libtorch with a GPU: the model trained there loads on the CPU
            run_cli("generate", "--model", self.dir / "run" / "model.safetensors", "--text", "hello",
                    "--out", self.dir / "c.clip.json")
        else:
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("--device: is cuda but this libtorch sees no CUDA GPU", r.stderr)
            self.assertFalse((self.dir / "run" / "model.safetensors").exists())

    def test_generate_takes_only_the_cpu(self):
        for device in ("cuda", "gpu0"):
            r = run_cli("generate", "--text", "hello", "--out", self.dir / "x.clip.json", "--device", device, check=False)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(f"--device: is '{device}'; generation runs on the CPU", r.stderr)
            self.assertFalse((self.dir / "x.clip.json").exists())

    def test_other_device_names_are_refused_by_every_command(self):
        commands = [
            ("evaluate", "--corpus", self.dir, "--out", self.dir / "x.json"),
            ("bench", "--only", "generator", "--quick"),
        ]
        for command in commands:
            r = run_cli(*command, "--device", "gpu0", check=False)
            self.assertEqual(r.returncode, 2, (command, r.stderr))
            self.assertIn("--device: is 'gpu0'; use cpu, cuda or cuda:N", r.stderr, command)


if __name__ == "__main__":
    unittest.main()
