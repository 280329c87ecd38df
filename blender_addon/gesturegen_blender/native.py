"""Finds the compiled `gesturegen` module: first the copy packaged inside this add-on's folder
(dist/gesturegen_blender.zip carries gesturegen*.so), else one on sys.path (PYTHONPATH=build/python
when running from a build tree). Import failures are kept, not raised, so the add-on still
enables and every operator can report why it cannot work."""
import importlib

_module = None
_error = None


def module():
    """The gesturegen module, or raises RuntimeError saying why it could not be imported."""
    global _module, _error
    if _module is not None:
        return _module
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


def input_error_types():
    """Exception types that mean bad input (reported to the user, never a crash)."""
    try:
        return (module().InputError, ValueError, OSError, RuntimeError)
    except RuntimeError:
        return (ValueError, OSError, RuntimeError)
