"""`gesturegen train` as data-parallel ranks (docs/training.md): two ranks train what one process
trains, from --nproc and from torchrun's variables alike; a killed rank stops the other; a
stopped two-rank run resumes to the uninterrupted run's model."""
import json
import os
import pathlib
import re
import signal
import socket
import struct
import subprocess
import tempfile
import time
import unittest

import numpy as np

from gesturegen_testing import CLI, SOURCE_DIR, run_cli

_DATA = None


def setUpModule():
    global _DATA
    _DATA = tempfile.TemporaryDirectory(prefix="gesturegen-it-dp-")
    root = pathlib.Path(_DATA.name)
    # One batch per epoch: 2 clips, half of them held out, leave 4 training segments.
    run_cli("corpus", "synth", "--out", root / "corpus_small", "--clips", 2, "--seed", 5, "--speakers", 1)
    run_cli("dataset", "build", "--source", root / "corpus_small", "--out", root / "small", "--val", 0.5, "--test", 0)
    # Five batches per epoch, for the runs that are stopped or killed midway.
    run_cli("corpus", "synth", "--out", root / "corpus_large", "--clips", 6, "--seed", 4, "--speakers", 2)
    run_cli("dataset", "build", "--source", root / "corpus_large", "--out", root / "large", "--val", 0.2, "--test", 0)


def tearDownModule():
    _DATA.cleanup()


def data(name):
    return pathlib.Path(_DATA.name) / name


def write_config(folder, **training):
    config = json.loads((SOURCE_DIR / "assets" / "configs" / "tiny.json").read_text())
    config["name"] = "tiny-data-parallel"
    config["training"].update(training)
    path = folder / "config.json"
    path.write_text(json.dumps(config))
    return path


def dropout_config(folder, family):
    """A tiny config of `family` whose networks drop out: the AST encoder's transformer, or a
    baseline's GRUs (and the Trimodal's text TCN and speaker sample)."""
    config = json.loads((SOURCE_DIR / "assets" / "configs" / "tiny.json").read_text())
    config["name"] = f"tiny-{family}-dropout"
    config["training"].update(pose_ae_epochs=1, gan_epochs=2, adversarial_start_epoch=0)
    if family == "ast":
        config["generator"]["backbone"] = "ast"
        config["generator"]["ast"].update(layers=2, dropout=0.3)
    else:
        config["family"] = family
        config["dictionary"] = {"enabled": False}
        config["baseline"] = {"hidden": 16, "layers": 2, "dropout": 0.3, "word_embedding_dims": 16,
                              "text_channels": 16, "text_levels": 2, "embedding_dims": 8}
    path = folder / f"{family}.json"
    path.write_text(json.dumps(config))
    return path


def tensors(path):
    """The network tensors of a safetensors file, read with the format's own layout."""
    raw = pathlib.Path(path).read_bytes()
    size = struct.unpack("<Q", raw[:8])[0]
    header = json.loads(raw[8:8 + size])
    types = {"F32": np.float32, "F64": np.float64, "I64": np.int64, "U8": np.uint8}
    out = {}
    for name, entry in header.items():
        if name == "__metadata__" or name.startswith("training."):
            continue
        begin, end = entry["data_offsets"]
        out[name] = np.frombuffer(raw[8 + size + begin:8 + size + end], dtype=types[entry["dtype"]]).reshape(entry["shape"])
    return out


def batch_norm_bias_pairs(names):
    """Biases that feed straight into a batch norm, with that norm's running mean. Their gradient
    is zero in exact arithmetic (the norm subtracts them again), so Adam turns float noise into
    ±lr steps on them whatever the number of ranks or threads."""
    pairs = set()
    for name in names:
        m = re.match(r"(.*)\.(\d+)\.bias$", name)
        norm = f"{m[1]}.{int(m[2]) + 1}" if m else None
        if norm is None:
            m = re.match(r"(.*)\.conv\.bias$", name)
            norm = f"{m[1]}.norm" if m else None
        if norm and f"{norm}.running_mean" in names:
            pairs |= {name, f"{norm}.running_mean"}
    return pairs


def share_within(a, b, tolerance=1e-4):
    """The share of tensor elements (batch-norm-fed biases left out) equal within `tolerance`."""
    skip = batch_norm_bias_pairs(set(a))
    close = total = 0
    for name in a:
        if name in skip:
            continue
        close += int((np.abs(a[name].astype(np.float64) - b[name].astype(np.float64)) <= tolerance).sum())
        total += a[name].size
    return close / total


def batch_lines(run):
    return [json.loads(line) for line in (run / "log.jsonl").read_text().splitlines() if '"step"' in line]


def validation_lines(run):
    return [json.loads(line) for line in (run / "log.jsonl").read_text().splitlines() if '"validation"' in line]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class DataParallelTraining(unittest.TestCase):
    def setUp(self):
        folder = tempfile.TemporaryDirectory(prefix="gesturegen-it-")
        self.addCleanup(folder.cleanup)
        self.dir = pathlib.Path(folder.name)

    def train(self, config, dataset, out, *extra):
        return run_cli("train", "--config", config, "--data", dataset, "--out", self.dir / out, *extra)

    def assert_same_first_steps(self, one, two, what):
        """The first two steps of two runs' batch lines: the same forward pass over the global
        batch, then the same update (averaged gradients, global batch-norm statistics). Later
        steps drift apart as two thread counts of one process do."""
        for x, y in zip(one[:2], two[:2]):
            for key, value in x.items():
                if isinstance(value, float):
                    self.assertAlmostEqual(y[key], value, delta=1e-5 * max(1.0, abs(value)), msg=f"{what} {key}")

    def assert_same_training(self, one, two, threads_twin, stage):
        """Rank-parallel run `two` against one-process run `one` (and its twin on 2 threads)."""
        a, b = batch_lines(self.dir / one), batch_lines(self.dir / two)
        self.assertEqual(len(a), len(b))
        self.assert_same_first_steps(a, b, stage)
        model = "checkpoint.safetensors" if stage == "pose-ae" else "model.safetensors"
        single, ranks = tensors(self.dir / one / model), tensors(self.dir / two / model)
        self.assertEqual(sorted(single), sorted(ranks))
        if stage == "gan":
            # The GAN's weights stay as close to the one-process run's as that run's own twin on 2
            # threads does (after 3 steps, within 1e-4: 81.19 % and 81.20 % of the elements on
            # this corpus, 99.98 % and 99.98 % on a fresh seed). In the pose-ae stage the ranks
            # drift further than a thread change on some data (89.6 % against 99.98 % on that
            # seed): its batch norms over 4-row shards round differently from torch's kernel, and
            # Adam amplifies it; the first steps above and SyncedBatchNorm.* check the arithmetic.
            float_noise = share_within(single, tensors(self.dir / threads_twin / model))
            self.assertGreaterEqual(share_within(single, ranks), min(0.995, float_noise) - 0.03, stage)
            for name in ("dictionary.ages", "dictionary.slot_segment", "dictionary.slot_clip", "dictionary.slot_words"):
                np.testing.assert_array_equal(single[name], ranks[name], err_msg=name)
            for name in ("dictionary.keys", "dictionary.values"):
                np.testing.assert_allclose(single[name], ranks[name], atol=1e-4, err_msg=name)
        # Every epoch, the ranks compared their weights and memory and found them identical.
        lines = validation_lines(self.dir / two)
        self.assertTrue(lines)
        for line in lines:
            self.assertEqual(line["ranks"]["world"], 2)
            if stage == "gan":
                self.assertRegex(line["ranks"]["dictionary_fingerprint"], r"^[0-9a-f]{16}$")

    def test_two_ranks_train_what_one_process_trains(self):
        config = write_config(self.dir, pose_ae_epochs=3, gan_epochs=3, adversarial_start_epoch=0)
        small = data("small")
        self.train(config, small, "pose_one", "--stage", "pose-ae", "--threads", 1)
        self.train(config, small, "pose_two", "--stage", "pose-ae", "--nproc", 2)
        self.assert_same_training("pose_one", "pose_two", None, "pose-ae")
        # The GAN stage from one pose autoencoder: the frozen encoder writes the memory's values.
        start = self.dir / "pose_one" / "checkpoint.safetensors"
        self.train(config, small, "gan_one", "--init-pose-autoencoder", start, "--threads", 1)
        self.train(config, small, "gan_two", "--init-pose-autoencoder", start, "--nproc", 2)
        self.train(config, small, "gan_twin", "--init-pose-autoencoder", start, "--threads", 2)
        self.assert_same_training("gan_one", "gan_two", "gan_twin", "gan")

    def test_dropout_follows_the_rows_not_the_ranks(self):
        # Every dropout mask (and the Trimodal's speaker sample) is drawn for the global batch:
        # two ranks see the numbers one process sees, so their first GAN steps agree as closely
        # as the dropout-free model's do. Drawn per rank, the masks would differ at once.
        for family in ("ast", "trimodal", "seq2seq"):
            with self.subTest(family=family):
                config = dropout_config(self.dir, family)
                self.train(config, data("small"), f"{family}_one", "--threads", 1)
                self.train(config, data("small"), f"{family}_two", "--nproc", 2)
                one = [line for line in batch_lines(self.dir / f"{family}_one") if line["stage"] == "gan"]
                two = [line for line in batch_lines(self.dir / f"{family}_two") if line["stage"] == "gan"]
                self.assertEqual(len(one), 2)
                self.assertEqual(len(two), 2)
                self.assert_same_first_steps(one, two, family)

    def test_torchrun_variables_make_the_same_run_as_nproc(self):
        config = write_config(self.dir, pose_ae_epochs=1, gan_epochs=2, adversarial_start_epoch=0)
        self.train(config, data("large"), "nproc", "--nproc", 2)
        port = free_port()
        ranks = []
        for rank in (0, 1):
            env = dict(os.environ, MASTER_ADDR="127.0.0.1", MASTER_PORT=str(port), WORLD_SIZE="2",
                       RANK=str(rank), LOCAL_RANK=str(rank))
            ranks.append(subprocess.Popen([str(CLI), "train", "--config", str(config), "--data", str(data("large")),
                                           "--out", str(self.dir / "torchrun"), "--threads", "1"],
                                          env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
        outputs = [p.communicate(timeout=300) for p in ranks]
        for p, (out, err) in zip(ranks, outputs):
            self.assertEqual(p.returncode, 0, err)
        self.assertIn("rank 1 of 2 (local rank 1, torchrun variables)", outputs[1][1])
        self.assertIn("model:", outputs[0][0])
        a, b = tensors(self.dir / "nproc" / "model.safetensors"), tensors(self.dir / "torchrun" / "model.safetensors")
        for name in a:
            np.testing.assert_array_equal(a[name], b[name], err_msg=name)

    def start_nproc(self, config, out, *extra):
        err = open(self.dir / f"{out}.stderr", "w+")
        self.addCleanup(err.close)
        process = subprocess.Popen([str(CLI), "train", "--config", str(config), "--data", str(data("large")),
                                    "--out", str(self.dir / out), "--nproc", "2", *map(str, extra)],
                                   stdout=subprocess.PIPE, stderr=err, text=True)
        self.addCleanup(lambda: process.poll() is None and process.kill())
        return process, err

    def wait_for_gan_batches(self, out, process):
        deadline = time.monotonic() + 120
        log = self.dir / out / "log.jsonl"
        while time.monotonic() < deadline and process.poll() is None:
            if log.exists() and '"stage":"gan"' in log.read_text():
                return
            time.sleep(0.05)
        self.fail(f"no GAN batch in {log}")

    def test_a_killed_rank_stops_the_other_with_a_message(self):
        config = write_config(self.dir, pose_ae_epochs=1, gan_epochs=500)
        process, err = self.start_nproc(config, "killed", "--rank-timeout", 20)
        self.wait_for_gan_batches("killed", process)
        err.seek(0)
        pid = int(re.search(r"rank 1 of 2 is process (\d+)", err.read())[1])
        os.kill(pid, signal.SIGKILL)
        process.communicate(timeout=60)
        err.seek(0)
        text = err.read()
        self.assertNotEqual(process.returncode, 0)
        self.assertIn("rank 1 (process", text)
        self.assertIn("rank 0 of 2: lost the other ranks during", text)

    def test_a_stopped_two_rank_run_resumes_to_the_uninterrupted_model(self):
        config = write_config(self.dir, pose_ae_epochs=1, gan_epochs=4, adversarial_start_epoch=1)
        self.train(config, data("large"), "whole", "--nproc", 2)
        process, err = self.start_nproc(config, "stopped")
        self.wait_for_gan_batches("stopped", process)
        process.send_signal(signal.SIGINT)
        out, _ = process.communicate(timeout=120)
        self.assertEqual(process.returncode, 0)
        self.assertIn("continue with --resume", out)
        self.train(config, data("large"), "stopped", "--nproc", 2, "--resume")
        a, b = tensors(self.dir / "whole" / "model.safetensors"), tensors(self.dir / "stopped" / "model.safetensors")
        for name in a:
            np.testing.assert_array_equal(a[name], b[name], err_msg=name)

    def test_a_two_rank_checkpoint_resumes_in_one_process(self):
        # The checkpoint counts global batches, so the world size may change between runs.
        config = write_config(self.dir, pose_ae_epochs=1, gan_epochs=3, adversarial_start_epoch=1)
        process, _ = self.start_nproc(config, "moved")
        self.wait_for_gan_batches("moved", process)
        process.send_signal(signal.SIGINT)
        process.communicate(timeout=120)
        self.assertEqual(process.returncode, 0)
        stopped_at = json.loads((self.dir / "moved" / "log.jsonl").read_text().splitlines()[-1])
        self.assertEqual(stopped_at["event"], "stopped")
        r = self.train(config, data("large"), "moved", "--resume", "--threads", 1)
        self.assertIn("model:", r.stdout)
        steps = [line["step"] for line in batch_lines(self.dir / "moved")]
        self.assertEqual(steps, list(range(len(steps))), "every global step once, none repeated or skipped")

    def test_ranks_reading_different_datasets_are_stopped_before_training(self):
        config = write_config(self.dir, pose_ae_epochs=1, gan_epochs=1, batch_size=4)
        port = free_port()
        ranks = []
        for rank, dataset in ((0, data("large")), (1, data("small"))):
            env = dict(os.environ, MASTER_ADDR="127.0.0.1", MASTER_PORT=str(port), WORLD_SIZE="2", RANK=str(rank))
            ranks.append(subprocess.Popen([str(CLI), "train", "--config", str(config), "--data", str(dataset),
                                           "--out", str(self.dir / f"mixed{rank}"), "--threads", "1"],
                                          env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
        for p in ranks:
            _, err = p.communicate(timeout=120)
            self.assertEqual(p.returncode, 1, err)
            self.assertIn("rank 1's number of training segments is 4 but rank 0's is", err)
        self.assertFalse((self.dir / "mixed0" / "checkpoint.safetensors").exists())

    def test_a_batch_the_ranks_cannot_share_and_a_bad_rank_are_refused(self):
        config = write_config(self.dir, pose_ae_epochs=1, gan_epochs=1)  # batch_size 8
        r = run_cli("train", "--config", config, "--data", data("large"), "--out", self.dir / "three", "--nproc", 3,
                    check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("training.batch_size: is 8, which 3 ranks cannot share equally", r.stderr)
        self.assertFalse((self.dir / "three" / "model.safetensors").exists())
        env = dict(os.environ, WORLD_SIZE="2", RANK="5", MASTER_PORT=str(free_port()))
        r = subprocess.run([str(CLI), "train", "--config", str(config), "--data", str(data("large")),
                            "--out", str(self.dir / "bad")], env=env, capture_output=True, text=True)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("environment: RANK: is 5; it must be 0 to 1", r.stderr)


if __name__ == "__main__":
    unittest.main()
