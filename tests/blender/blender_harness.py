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
can do (see features()) instead of comparing version numbers.
Every temporary file of a run (the user folders, the tests' TemporaryDirectory folders, the
packaged add-on, Blender's own session folder in module mode) goes below one scratch folder,
removed on every way out: the harness leaves through os._exit, which skips Python's finalizers,
and each run would otherwise leave about 120 MB in /tmp (an installed add-on carries MiniLM)."""
import os
import runpy
import shutil
import sys
import tempfile


def _script_and_args():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    if not args:
        raise SystemExit("usage: blender_harness.py SCRIPT [ARGS...] (after -- inside the blender program)")
    return os.path.abspath(args[0]), args[1:]


def _scratch_folder():
    """One folder for every temporary file of this run, also for the processes it starts."""
    root = tempfile.mkdtemp(prefix="gesturegen-blender-run-")
    os.environ["TMPDIR"] = root
    tempfile.tempdir = root
    return root


def _isolate_user_folders(scratch):
    """Before `import bpy` in module mode: Blender's per-user folders in the scratch folder."""
    root = os.path.join(scratch, "user")
    os.environ["BLENDER_USER_RESOURCES"] = root  # 4.2+: config, scripts, extensions below it
    for name in ("CONFIG", "SCRIPTS", "DATAFILES", "EXTENSIONS"):
        os.environ[f"BLENDER_USER_{name}"] = os.path.join(root, name.lower())


def _leave(code, folders):
    sys.stdout.flush()
    sys.stderr.flush()
    for folder in folders:
        shutil.rmtree(folder, ignore_errors=True)
    os._exit(code)


def main():
    script, args = _script_and_args()
    in_program = "bpy" in sys.modules  # the blender program imported bpy before running us
    scratch = _scratch_folder()
    if not in_program:
        _isolate_user_folders(scratch)
    import bpy

    if not in_program:
        bpy.ops.wm.read_factory_settings(use_empty=False)
    # The program made its session folder (bpy.app.tempdir) before the harness ran, and removes
    # it at its own exit, which os._exit skips; in the module it lies in the scratch folder.
    temporary = [scratch, bpy.app.tempdir] if in_program else [scratch]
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
            _leave(stop.code if isinstance(stop.code, int) else 1, temporary)
    except BaseException:
        import traceback

        traceback.print_exc()
        _leave(1, temporary)  # the program's --python-exit-code and the module's exit status alike
    if not in_program:  # the module's teardown at interpreter exit adds nothing a test needs
        _leave(0, temporary)
    # The program goes on to its own clean exit; the scratch folder goes first.
    shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
