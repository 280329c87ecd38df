"""`gesturegen train` makes, bit for bit, the runs recorded in tests/fixtures/trainer_fingerprints.json
(issue 33): the bytes of every tensor of model.safetensors and, by group, of checkpoint.safetensors
(optimiser moments, weight-average sums, RNG state), both files' training state and model config,
config.json, and every loss and validation line of log.jsonl. The fixture was recorded with the
trainer as it was before it was split into named steps, so any change to what training computes,
in what order, or what it saves shows up here. Timings and provenance (start time, paths) are left
out; everything else came out the same in two trainings of the recipe.

The recipe: the tiny config at one libtorch thread, 2 pose-ae and 3 GAN epochs of five batches,
adversarial terms from GAN epoch 1, weights averaged over the last 2 epochs, the word-audio swap
on, a validation split; trained whole, stopped at the stage boundary and resumed, and as two
data-parallel ranks. The bytes depend on the libtorch build and the machine's float kernels (a run
on more threads may round differently); re-record, only when training is meant to change, saying why:
    GESTUREGEN_CLI=build/bin/gesturegen /usr/bin/python3 tests/integration/test_trainer_fingerprints.py --record
which trains the recipe twice and refuses to write unless both trainings agree."""
import hashlib
import json
import os
import pathlib
import struct
import sys
import tempfile
import unittest

from gesturegen_testing import SOURCE_DIR, run_cli

FIXTURE = SOURCE_DIR / "tests" / "fixtures" / "trainer_fingerprints.json"

# On top of assets/configs/tiny.json: every step of the trainer runs in a few seconds.
TRAINING = {"pose_ae_epochs": 2, "gan_epochs": 3, "adversarial_start_epoch": 1, "average_last_epochs": 2,
            "word_audio_swap": 0.3}

# Each run: the `gesturegen train` calls into one run folder, after --config, --data and --out.
RUNS = {
    "whole": [["--threads", 1]],
    # Stopped after the pose-ae stage, resumed: optimisers, RNG and position from the checkpoint.
    "stage_split_resumed": [["--threads", 1, "--stage", "pose-ae"], ["--threads", 1, "--resume"]],
    # Two ranks of one libtorch thread each: the all-gathered memory write, gradient averaging.
    "two_ranks": [["--nproc", 2]],
}

# Log keys that measure time, not training.
_TIMING_KEYS = {"seconds", "collective_seconds"}


def make_dataset(root):
    """The data-parallel test's larger set: 6 clips of 2 speakers, 20 % held out: 47 training
    segments (five batches of the tiny config's 8, the ragged tail dropped) and 7 validation ones."""
    run_cli("corpus", "synth", "--out", root / "corpus", "--clips", 6, "--seed", 4, "--speakers", 2)
    run_cli("dataset", "build", "--source", root / "corpus", "--out", root / "data", "--val", 0.2, "--test", 0)
    config = json.loads((SOURCE_DIR / "assets" / "configs" / "tiny.json").read_text())
    config["training"].update(TRAINING)
    (root / "tiny.json").write_text(json.dumps(config))
    return root / "tiny.json", root / "data"


def digest(*parts):
    """The first 16 hex digits of SHA-256 over the parts (bytes or text)."""
    h = hashlib.sha256()
    for part in parts:
        h.update(part if isinstance(part, bytes) else str(part).encode())
    return h.hexdigest()[:16]


def tensor_fingerprints(path):
    """Each tensor's name → digest of its dtype, shape and bytes; and the file's __metadata__."""
    raw = pathlib.Path(path).read_bytes()
    size = struct.unpack("<Q", raw[:8])[0]
    header = json.loads(raw[8:8 + size])
    metadata = header.pop("__metadata__", {})
    fingerprints = {}
    for name, entry in sorted(header.items()):
        begin, end = entry["data_offsets"]
        fingerprints[name] = digest(entry["dtype"], entry["shape"], raw[8 + size + begin:8 + size + end])
    return fingerprints, metadata


def group_of(name):
    """A tensor's part of the network ("generator.audio_encoder") or of the training state
    ("training.adam.generator")."""
    return ".".join(name.split(".")[:3 if name.startswith("training.") else 2])


def grouped(fingerprints):
    """One digest per group of tensors: a checkpoint holds 500 tensors, too many to list."""
    groups = {}
    for name, fingerprint in sorted(fingerprints.items()):
        groups.setdefault(group_of(name), []).append(name + fingerprint)
    return {group: digest(*parts) for group, parts in groups.items()}


def training_state(metadata):
    """The checkpoint's position, averaged epochs and RNG; the dictionary's RNG (a long text) as a digest."""
    state = json.loads(metadata["training_state"])
    if "dictionary_rng" in state:
        state["dictionary_rng"] = digest(state["dictionary_rng"])
    return state


def deterministic_log(run):
    """log.jsonl without its timings."""
    lines = [json.loads(line) for line in (run / "log.jsonl").read_text().splitlines()]
    return [{k: v for k, v in line.items() if k not in _TIMING_KEYS} for line in lines]


def observe(run):
    """What the fixture records of one run folder: the config it wrote, each file's training state,
    model config and tensors, and the log. Provenance is left out: it holds the start time and the
    temporary paths."""
    observed = {"config.json": digest((run / "config.json").read_bytes())}
    for file in ("model.safetensors", "checkpoint.safetensors"):
        fingerprints, metadata = tensor_fingerprints(run / file)
        observed[file] = {"training_state": training_state(metadata), "model_config": digest(metadata["model_config"]),
                          "tensor_groups": grouped(fingerprints)}
        if file == "model.safetensors":
            observed[file]["tensors"] = fingerprints
    log = deterministic_log(run)
    observed["log"] = {"sha256": digest(json.dumps(log, sort_keys=True)), "lines": log}
    return observed


def recorded(observed, name):
    """What the fixture keeps of a run: every run's digests, and the tensor list and log lines of
    the whole run only (the other runs' would repeat them or differ by float rounding alone)."""
    if name == "whole":
        return observed
    kept = json.loads(json.dumps(observed))
    kept["log"].pop("lines")
    kept["model.safetensors"].pop("tensors")
    return kept


def train_recipe(root):
    """Trains every run of RUNS under root; returns {run: observe(run)}."""
    config, data = make_dataset(root)
    observed = {}
    for name, calls in RUNS.items():
        for extra in calls:
            run_cli("train", "--config", config, "--data", data, "--out", root / name, *extra)
        observed[name] = observe(root / name)
    return observed


# What decides how the float kernels round: the processor and the vector instructions OpenBLAS
# and libtorch pick from it. A fixture recorded on another kind of processor cannot be met bit for
# bit here, so the test skips there, naming both (re-record on the new kind with --record).
_KERNEL_FLAGS = ("avx", "avx2", "fma", "avx512f", "avx512bw", "avx512vl", "avx512_vnni", "avx512_bf16", "amx_tile")


def float_kernels():
    model, flags = "unknown", set()
    for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "model name":
            model = value.strip()
        elif key.strip() == "flags":
            flags = set(value.split())
            break
    return {"cpu": model, "flags": [f for f in _KERNEL_FLAGS if f in flags],
            "openblas_coretype": os.environ.get("OPENBLAS_CORETYPE", "")}


_OBSERVED = None
_SCRATCH = None


def setUpModule():
    global _OBSERVED, _SCRATCH
    recorded_on = json.loads(FIXTURE.read_text())["recipe"].get("float_kernels")
    if recorded_on != float_kernels():
        raise unittest.SkipTest(f"the fixture was recorded on {recorded_on}; this machine is {float_kernels()}: "
                                "re-record with --record to check the trainer here")
    _SCRATCH = tempfile.TemporaryDirectory(prefix="gesturegen-it-fingerprints-")
    _OBSERVED = train_recipe(pathlib.Path(_SCRATCH.name))


def tearDownModule():
    _SCRATCH.cleanup()


class TrainerFingerprints(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.fixture = json.loads(FIXTURE.read_text())["runs"]

    def assert_same_run(self, name):
        expected, observed = self.fixture[name], _OBSERVED[name]
        self.assertEqual(observed["config.json"], expected["config.json"], f"{name}: config.json")
        for file in ("model.safetensors", "checkpoint.safetensors"):
            want, got = expected[file], observed[file]
            self.assertEqual(got["training_state"], want["training_state"], f"{name}/{file}: training_state")
            self.assertEqual(got["model_config"], want["model_config"], f"{name}/{file}: model_config")
            if "tensors" in want:
                self.assertEqual(sorted(got["tensors"]), sorted(want["tensors"]), f"{name}/{file}: tensor names")
                changed = [t for t in want["tensors"] if got["tensors"][t] != want["tensors"][t]]
                self.assertEqual(changed, [], f"{name}/{file}: tensors whose bytes changed")
            changed = sorted(g for g in set(want["tensor_groups"]) | set(got["tensor_groups"])
                             if want["tensor_groups"].get(g) != got["tensor_groups"].get(g))
            self.assertEqual(changed, [], f"{name}/{file}: groups of tensors that changed")
        if "lines" in expected["log"]:
            want_log, got_log = expected["log"]["lines"], observed["log"]["lines"]
            self.assertEqual(len(got_log), len(want_log), f"{name}: log lines")
            for i, (got, want) in enumerate(zip(got_log, want_log)):
                self.assertEqual(got, want, f"{name}: log.jsonl line {i + 1}")
        self.assertEqual(observed["log"]["sha256"], expected["log"]["sha256"], f"{name}: log.jsonl")

    def test_a_whole_run(self):
        self.assert_same_run("whole")

    def test_a_run_stopped_between_the_stages_and_resumed(self):
        self.assert_same_run("stage_split_resumed")

    def test_two_data_parallel_ranks(self):
        self.assert_same_run("two_ranks")

    def test_the_resumed_run_ends_with_the_whole_runs_model(self):
        # The fixture's own consistency: resuming at the stage boundary changes nothing.
        whole, resumed = self.fixture["whole"], self.fixture["stage_split_resumed"]
        for file in ("model.safetensors", "checkpoint.safetensors"):
            self.assertEqual(resumed[file]["tensor_groups"], whole[file]["tensor_groups"], file)
            self.assertEqual(resumed[file]["training_state"], whole[file]["training_state"], file)


def record():
    """Trains the recipe twice; writes the fixture when both agree, else says what differs."""
    runs = []
    for attempt in range(2):
        with tempfile.TemporaryDirectory(prefix="gesturegen-record-") as root:
            runs.append(train_recipe(pathlib.Path(root)))
    if runs[0] != runs[1]:
        for name in RUNS:
            for key in runs[0][name]:
                if runs[0][name][key] != runs[1][name][key]:
                    print(f"differs between two trainings: {name} {key}", file=sys.stderr)
        sys.exit(1)
    document = {"recipe": {"config": "assets/configs/tiny.json", "training": TRAINING,
                           "dataset": "corpus synth --clips 6 --seed 4 --speakers 2; dataset build --val 0.2 --test 0",
                           "runs": RUNS, "float_kernels": float_kernels()},
                "runs": {name: recorded(observed, name) for name, observed in runs[0].items()}}
    FIXTURE.write_text(json.dumps(document, indent=1, sort_keys=True) + "\n")
    print(f"wrote {FIXTURE} ({FIXTURE.stat().st_size} bytes)")


if __name__ == "__main__":
    if "--record" in sys.argv:
        record()
    else:
        unittest.main()
