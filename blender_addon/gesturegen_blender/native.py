"""Finds the compiled `gesturegen` module: first the copy packaged inside this add-on's folder
(dist/gesturegen_blender.zip carries one per CPython ABI, gesturegen.cpython-3XX-*.so, and Python
picks its own), else one on sys.path (PYTHONPATH=build/python when running from a build tree).
Import failures are kept, not raised, so the add-on still enables and every operator can report
why it cannot work.

The packaged module's espeak-ng and PocketSphinx are the zip's own copies, which must read the
zip's copies of their data (assets/speech), not whatever the machine has (or lacks): the
variables that name those folders are set before the module is first used."""
import importlib
import os

_SPEECH = os.path.join(os.path.dirname(os.path.abspath(__file__)), "assets", "speech")

_module = None
_error = None


def module():
    """The gesturegen module, or raises RuntimeError saying why it could not be imported."""
    global _module, _error
    if _module is not None:
        return _module
    _use_packaged_speech_data()
    errors = []
    for name in (__package__ + ".gesturegen", "gesturegen"):
        try:
            _module = importlib.import_module(name)
            _error = None
            return _module
        except ImportError as error:  # keep looking; say what each place said
            errors.append(f"{name}: {error}")
    _error = "the compiled gesturegen module was not found (" + "; ".join(errors) + ")"
    raise RuntimeError(_error)


def _use_packaged_speech_data():
    """espeak-ng reads $ESPEAK_DATA_PATH/espeak-ng-data; gesturegen's recogniser and aligner read
    $GESTUREGEN_SPEECH_MODEL (core/speech/speech_model.h). Both are read at each use, and the
    espeak-ng process gesturegen forks inherits them."""
    if os.path.isdir(os.path.join(_SPEECH, "espeak-ng-data")):
        os.environ["ESPEAK_DATA_PATH"] = _SPEECH
    if os.path.isdir(os.path.join(_SPEECH, "pocketsphinx")):
        os.environ["GESTUREGEN_SPEECH_MODEL"] = os.path.join(_SPEECH, "pocketsphinx")


def input_error_types():
    """Exception types that mean bad input (reported to the user, never a crash)."""
    try:
        return (module().InputError, ValueError, OSError, RuntimeError)
    except RuntimeError:
        return (ValueError, OSError, RuntimeError)
