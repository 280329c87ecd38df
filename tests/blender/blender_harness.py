"""Runs one test script of tests/blender the same way in every Blender the project tests:
  - the Blender program (Debian's 3.4.1):
      blender -b --factory-startup --python-exit-code 1 --python blender_harness.py -- SCRIPT
  - Blender as a Python module (`bpy` 4.5 LTS / 5.0 from PyPI, in tools/venvs/bpyNN):
      tools/venvs/bpyNN/bin/python blender_harness.py SCRIPT
In both, the script runs as __main__ with its own folder first on sys.path, after factory
settings; an exception or a non-zero SystemExit fails the run with exit code 1 or that code.
The module has no --factory-startup: it would read the user's preferences at `import bpy`, so
the harness points Blender's user folders (config, scripts, extensions) at a fresh temporary
folder first, and loads factory settings. Tests ask `blender_harness.FEATURES` what this Blender
can do (see features()) instead of comparing version numbers."""
import os
import runpy
import sys
import tempfile


def _script_and_args():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    if not args:
        raise SystemExit("usage: blender_harness.py SCRIPT [ARGS...] (after -- inside the blender program)")
    return os.path.abspath(args[0]), args[1:]


def _isolate_user_folders():
    """Before `import bpy` in module mode: Blender's per-user folders in a temporary folder."""
    root = tempfile.mkdtemp(prefix="gesturegen-blender-user-")
    os.environ["BLENDER_USER_RESOURCES"] = root  # 4.2+: config, scripts, extensions below it
    for name in ("CONFIG", "SCRIPTS", "DATAFILES", "EXTENSIONS"):
        os.environ[f"BLENDER_USER_{name}"] = os.path.join(root, name.lower())
    return root


def main():
    script, args = _script_and_args()
    in_program = "bpy" in sys.modules  # the blender program imported bpy before running us
    if not in_program:
        _isolate_user_folders()
    import bpy

    if not in_program:
        bpy.ops.wm.read_factory_settings(use_empty=False)
    print(f"blender_harness: {os.path.basename(script)} in Blender {bpy.app.version_string} "
          f"({'the blender program' if in_program else 'the bpy module'}, Python {sys.version.split()[0]})",
          flush=True)
    sys.argv = [script, *args]
    sys.path.insert(0, os.path.dirname(script))
    try:
        runpy.run_path(script, run_name="__main__")
    except SystemExit as stop:
        if stop.code not in (None, 0):
            print(f"blender_harness: {os.path.basename(script)} exited with {stop.code}", flush=True)
            os._exit(stop.code if isinstance(stop.code, int) else 1)
    except BaseException:
        import traceback

        traceback.print_exc()
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(1)  # the program's --python-exit-code and the module's exit status alike
    sys.stdout.flush()
    sys.stderr.flush()
    if not in_program:  # the module's teardown at interpreter exit adds nothing a test needs
        os._exit(0)


if __name__ == "__main__":
    main()
