"""The source folders form layers, and every `#include "core/…"`, `"retarget/…"` and
`"blender_addon/…"` in core/, retarget/ and blender_addon/module/ points down them
(docs/architecture.md, "Folders and the wall"). A folder includes its own files and those of
folders in layers below its own, never one beside it or above it. The wall between what runs a
model and what trains one is checked on its own as well: generation, the model, its files and
its inputs include nothing from core/train or core/evaluate; core/train includes nothing from
core/generate or core/evaluate; nothing includes core/cli. Reads the sources only: needs no
build."""
import os
import pathlib
import re
import unittest

SOURCE_DIR = pathlib.Path(os.environ.get("GESTUREGEN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))

# Bottom to top. A new folder goes into the lowest layer above everything it includes.
LAYERS = [
    ["core/common"],
    ["core/image", "core/skeleton", "core/text"],
    ["core/audio", "core/metrics", "core/study"],
    ["core/data", "core/speech", "core/gesture_memory"],  # gesture_memory: the gesture memory's rules, torch-free
    ["core/figure", "core/model", "retarget", "core/gesture_dictionary"],  # gesture_dictionary: the user's entries, torch-free
    ["core/model_files"],   # safetensors, checkpoints, the MiniLM file: what a model file holds
    ["core/runtime"],       # the torch-free inference runtime: the networks on Eigen, from a model file
    ["core/model_inputs"],  # the text featuriser a model reads, per-frame word features
    ["core/generate", "core/train"],  # the wall: neither includes the other
    ["core/evaluate"],      # long-form evaluation: generates, as a user would, and scores
    ["core/bench"],
    ["core/networks"],      # the table the CLI and the Python module reach the networks through
    ["core/cli", "blender_addon/module"],
]

SCANNED = ["core", "retarget", "blender_addon/module"]
INCLUDE = re.compile(r'^\s*#\s*include\s*"((?:core|retarget|blender_addon)/[^"]+)"')

RUNTIME = ["core/gesture_memory", "core/gesture_dictionary", "core/model", "core/model_files", "core/runtime", "core/model_inputs",
           "core/generate"]
TRAINING = ["core/train", "core/evaluate"]
# Folders whose every file builds without libtorch (issue #31: generation loads none).
TORCH_FREE = ["core/runtime"]
TORCH_INCLUDE = re.compile(r'^\s*#\s*include\s*<(?:torch|ATen|c10)/')


def folder_of(path):
    """The layered folder a source path ("core/train/trainer.h") belongs to ("core/train")."""
    parts = pathlib.PurePosixPath(path).parts
    if parts[0] == "core" and len(parts) > 2:
        return "/".join(parts[:2])
    if parts[0] == "retarget":
        return "retarget"
    if parts[:2] == ("blender_addon", "module"):
        return "blender_addon/module"
    return None


def layer_index():
    return {folder: i for i, layer in enumerate(LAYERS) for folder in layer}


def project_includes(source_dir):
    """(file, line number, included path) for every project include of the scanned folders."""
    found = []
    for top in SCANNED:
        for file in sorted((source_dir / top).rglob("*")):
            if file.suffix not in (".h", ".cpp") or not file.is_file():
                continue
            name = file.relative_to(source_dir).as_posix()
            for number, line in enumerate(file.read_text(encoding="utf-8").splitlines(), 1):
                match = INCLUDE.match(line)
                if match:
                    found.append((name, number, match.group(1)))
    return found


def torch_includers(source_dir, includes):
    """The project files that include libtorch, directly (<torch/…>, <ATen/…>, <c10/…>) or through
    project headers that do, each with the chain of includes that reaches it."""
    chains = {}
    for top in SCANNED:
        for file in (source_dir / top).rglob("*"):
            if file.suffix in (".h", ".cpp") and file.is_file():
                for line in file.read_text(encoding="utf-8").splitlines():
                    if TORCH_INCLUDE.match(line):
                        chains[file.relative_to(source_dir).as_posix()] = [line.strip()]
                        break
    changed = True
    while changed:
        changed = False
        for name, _, included in includes:
            if name not in chains and included in chains:
                chains[name] = [f'#include "{included}"'] + chains[included]
                changed = True
    return chains


def layer_violations(includes):
    """One line per include that points sideways or up the layers, or out of them."""
    layers = layer_index()
    problems = []
    for name, number, included in includes:
        own, other = folder_of(name), folder_of(included)
        where = f"{name}:{number}: #include \"{included}\""
        if own not in layers:
            problems.append(f"{where}: {own or name} is in no layer of LAYERS (test_include_layers.py): place it")
        elif other not in layers:
            problems.append(f"{where}: {other or included} is in no layer of LAYERS (test_include_layers.py)")
        elif other != own and layers[other] >= layers[own]:
            side = "beside" if layers[other] == layers[own] else "above"
            problems.append(f"{where}: {own} (layer {layers[own]}) may include only its own files and those of "
                            f"the layers below it; {other} (layer {layers[other]}) is {side} it")
    return problems


def crossings(includes, from_folders, to_folders):
    """The includes of files in from_folders that name a file in to_folders."""
    return [f"{name}:{number}: #include \"{included}\"" for name, number, included in includes
            if folder_of(name) in from_folders and folder_of(included) in to_folders]


class IncludeLayers(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.includes = project_includes(SOURCE_DIR)

    def test_the_scan_finds_the_includes(self):
        # A reader that found nothing would pass every rule below.
        self.assertIn(("core/generate/long_form_generation.cpp", 1, "core/generate/long_form_generation.h"),
                      self.includes)
        self.assertGreater(len(self.includes), 500)
        self.assertTrue(any(name.startswith("blender_addon/module/") for name, _, _ in self.includes))
        self.assertTrue(any(name.startswith("retarget/") for name, _, _ in self.includes))

    def test_every_included_file_exists(self):
        missing = [f"{name}:{number}: #include \"{included}\"" for name, number, included in self.includes
                   if not (SOURCE_DIR / included).is_file()]
        if missing:
            self.fail("includes of files that are not there:\n" + "\n".join(missing))

    def test_every_folder_with_sources_has_a_layer(self):
        layers = layer_index()
        folders = {folder_of(p.relative_to(SOURCE_DIR).as_posix())
                   for top in SCANNED for p in (SOURCE_DIR / top).rglob("*") if p.suffix in (".h", ".cpp")}
        unplaced = sorted(f for f in folders if f not in layers)
        if unplaced:
            self.fail("folders in no layer of LAYERS (test_include_layers.py): place them: " + ", ".join(unplaced))

    def test_every_include_points_down_the_layers(self):
        problems = layer_violations(self.includes)
        if problems:
            self.fail("includes against the layers:\n" + "\n".join(problems))

    def test_what_runs_a_model_includes_nothing_from_training_or_evaluation(self):
        problems = crossings(self.includes, RUNTIME, TRAINING)
        if problems:
            self.fail("the runtime reaches across the wall:\n" + "\n".join(problems))

    def test_the_torch_free_folders_reach_no_libtorch(self):
        chains = torch_includers(SOURCE_DIR, self.includes)
        self.assertIn("core/model/minilm_encoder.h", chains)  # the scan finds libtorch where it is
        problems = [f"{name}: " + " -> ".join(chain) for name, chain in sorted(chains.items())
                    if folder_of(name) in TORCH_FREE]
        if problems:
            self.fail("torch-free folders that include libtorch:\n" + "\n".join(problems))

    def test_training_includes_nothing_from_generation_or_evaluation(self):
        problems = crossings(self.includes, ["core/train"], ["core/generate", "core/evaluate"])
        if problems:
            self.fail("training reaches across the wall:\n" + "\n".join(problems))

    def test_nothing_includes_the_cli(self):
        problems = crossings(self.includes, set(layer_index()) - {"core/cli"}, ["core/cli"])
        if problems:
            self.fail("includes of the CLI from below it:\n" + "\n".join(problems))

    def test_a_bad_include_is_named_with_its_file_and_line(self):
        # The checks themselves, on includes no source holds.
        bad = [("core/generate/long_form_generation.cpp", 7, "core/train/trainer.h"),
               ("core/model_files/checkpoint.cpp", 3, "core/generate/long_form_generation.h"),
               ("core/train/trainer.cpp", 2, "core/evaluate/corpus_evaluation.h"),
               ("core/data/clip.cpp", 9, "core/cli/commands.h"),
               ("core/newfolder/thing.cpp", 1, "core/common/input_error.h")]
        problems = layer_violations(bad)
        self.assertEqual(len(problems), len(bad), problems)
        wall = layer_index()["core/generate"]  # counted, so a layer added below keeps this test true
        self.assertTrue(problems[0].startswith(
            'core/generate/long_form_generation.cpp:7: #include "core/train/trainer.h": '
            f'core/generate (layer {wall}) may include'))
        self.assertIn(f"core/train (layer {wall}) is beside it", problems[0])
        self.assertIn(f"core/generate (layer {wall}) is above it", problems[1])
        self.assertIn("core/newfolder is in no layer", problems[4])
        self.assertEqual(len(crossings(bad, RUNTIME, TRAINING)), 1)
        self.assertEqual(len(crossings(bad, ["core/train"], ["core/generate", "core/evaluate"])), 1)


if __name__ == "__main__":
    unittest.main()
