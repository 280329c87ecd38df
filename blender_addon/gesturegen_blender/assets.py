"""Where the bundled files are: inside the installed add-on (the zip puts them in
gesturegen_blender/assets/) or, when the add-on runs from the source tree, the repository's
assets/ folder two levels up."""
import os

_HERE = os.path.dirname(os.path.abspath(__file__))
_SEARCH = (os.path.join(_HERE, "assets"), os.path.join(_HERE, "..", "..", "assets"))


def find(*relative):
    """The first existing bundled file or folder at assets/<relative...>, or None."""
    for root in _SEARCH:
        path = os.path.normpath(os.path.join(root, *relative))
        if os.path.exists(path):
            return path
    return None


def default_rig():
    return find("rigs", "default.glb")


def demo_model():
    """The bundled demo model (a folder or file under assets/models/), or None."""
    for name in ("demo", "demo.safetensors", "demo.gesturegen"):
        path = find("models", name)
        if path:
            return path
    return None
