"""The clean-root tier: installs the extension zip into a root that holds only Blender and runs an
artist's session there (test_extension_journey.py), then checks its glTF export with the Khronos
validator outside, where the validator is installed.

usage: /usr/bin/python3 tests/clean_root/run_journey.py ROOT_NAME [SCRIPT]
  ROOT_NAME  a root of tools/clean_roots (scripts/setup_clean_roots.sh), e.g. debian13-bpy52
  SCRIPT     the Blender test to run there (default tests/clean_root/test_extension_journey.py);
             tests/blender's add-on tests run too, without the CLI comparisons (no CLI inside)

Outside the root, before it starts, flite speaks the tests' sentence into the output folder
(speech.wav, the sentence beside it in speech.txt; test_addon_support.flite_speech reads them):
the voice PocketSphinx's recogniser understands. The root has no flite and needs none: the WAV
stands for the user's recording. The repository is bound read-only at its own path, the output
folder read-write. Every glTF file the script leaves there must pass the Khronos validator.
$GESTUREGEN_ADDON_ZIP names the zip (ctest's fixture addon.package makes it)."""
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
SKIP = 77  # ctest's SKIP_RETURN_CODE for the clean-root tests
SENTENCE = "We point over there, and then we come back home to sit by a warm fire."  # = test_addon_support.FLITE_SENTENCE


def fail(message):
    print(f"run_journey: {message}", flush=True)
    raise SystemExit(1)


def main():
    if len(sys.argv) not in (2, 3):
        raise SystemExit(__doc__.split("\n\n")[1])
    script = pathlib.Path(sys.argv[2]).resolve() if len(sys.argv) == 3 else \
        SOURCE_DIR / "tests" / "clean_root" / "test_extension_journey.py"
    root = SOURCE_DIR / "tools" / "clean_roots" / sys.argv[1]
    if os.geteuid() != 0:
        # ctest counts this exit status as a skip (SKIP_RETURN_CODE in tests/CMakeLists.txt): a
        # developer without root still runs every other tier.
        print("run_journey: skipped: chroot and mount need root, and scripts/setup.sh makes the roots only as root",
              flush=True)
        raise SystemExit(SKIP)
    if not (root / "opt" / "bpy" / "bin" / "python").exists():
        fail(f"no clean root {root}: scripts/setup.sh makes it (scripts/setup_clean_roots.sh)")
    zip_path = pathlib.Path(os.environ.get("GESTUREGEN_ADDON_ZIP", ""))
    if not zip_path.is_file():
        fail(f"no extension zip {zip_path}: ctest's fixture addon.package makes it")

    with tempfile.TemporaryDirectory(prefix="gesturegen-clean-root-") as out:
        out = pathlib.Path(out)
        subprocess.run(["flite", "-voice", "awb", "-t", SENTENCE, "-o", str(out / "speech.wav")], check=True)
        (out / "speech.txt").write_text(SENTENCE)
        harness = SOURCE_DIR / "tests" / "blender" / "blender_harness.py"
        command = [str(SOURCE_DIR / "scripts" / "in_clean_root.sh"), str(root),
                   "--bind", f"{SOURCE_DIR}:ro", "--bind", f"{zip_path.resolve().parent}:ro", "--bind", str(out),
                   "--env", f"GESTUREGEN_ADDON_ZIP={zip_path.resolve()}", "--env", f"GESTUREGEN_JOURNEY_OUT={out}",
                   "--env", f"GESTUREGEN_FLITE_SPEECH={out / 'speech.wav'}",
                   "--env", "GESTUREGEN_CLI=",  # the checkout's CLI needs the host's libraries
                   "--", "/opt/bpy/bin/python", str(harness), str(script)]
        print("run_journey:", " ".join(command), flush=True)
        if subprocess.run(command).returncode != 0:
            fail(f"the session in {root.name} failed (above)")

        for glb in sorted(out.glob("*.glb")):
            validate(glb)
    print(f"run_journey: {root.name} {script.name}: passed", flush=True)


def validate(glb):
    validator = SOURCE_DIR / "tests" / "tools" / "validate_gltf.mjs"
    ran = subprocess.run([shutil.which("node") or "node", str(validator), str(glb)], capture_output=True, text=True)
    if ran.returncode != 0:
        fail(f"the glTF validator could not run: {ran.stderr}")
    report = json.loads(ran.stdout)
    print(f"run_journey: gltf-validator on {glb.name}: {report['errors']} errors, {report['warnings']} warnings",
          flush=True)
    # Blender's glTF exporter keeps the character's mesh under its armature's node, as Blender
    # parents it, and the validator warns that such a skinned mesh ignores its parents'
    # transforms (glTF skins by the joints alone). That is the exporter's own behaviour for every
    # character parented the usual way (KhronosGroup/glTF-Blender-IO issue 1626, open), not the
    # add-on's, and the clip plays the same either way. Any other finding fails.
    findings = [m for m in report["messages"] if m["severity"] in ("error", "warning")
                and m["code"] != "NODE_SKINNED_MESH_NON_ROOT"]
    if report["errors"] or findings:
        fail(f"{glb.name}: {findings}")


if __name__ == "__main__":
    main()
