"""The clip an Action was made from, kept on the Action (saved in the .blend) so it can later be
exported through gesturegen's own glTF exporter. Stored: dir_vecs flattened (frames × 27, in the
clip's frame), fps (the clip's, seconds = frame / fps), frame name, the bone map used (JSON), the
scene frame the clip's frame 0 was placed at, and whether the hands were kept out of the body (so
an export retargets the clip as the Action was keyed)."""
import json

import numpy as np

_KEY = "gesturegen_clip"


def store(action, clip, bonemap, start_frame, body_collision=True):
    dir_vecs = np.asarray(clip["dir_vecs"], dtype=np.float32).reshape(-1, 27)
    action[_KEY] = {
        "dir_vecs": dir_vecs.ravel().tolist(),
        "fps": float(clip.get("fps", 15.0)),
        "frame": str(clip.get("frame", "dataset")),
        "bonemap": json.dumps(bonemap),
        "start_frame": int(start_frame),
        "body_collision": bool(body_collision),
    }


def load(action):
    """(clip dict, bonemap dict, start frame) or None when the action holds no gesturegen clip.
    The clip dict carries "body_collision" (True for Actions stored before it was recorded)."""
    if action is None or _KEY not in action:
        return None
    stored = action[_KEY]
    dir_vecs = np.array(stored["dir_vecs"], dtype=np.float32).reshape(-1, 9, 3)
    clip = {"dir_vecs": dir_vecs, "fps": float(stored["fps"]), "frame": str(stored["frame"]),
            "body_collision": bool(stored.get("body_collision", True))}
    return clip, json.loads(stored["bonemap"]), int(stored["start_frame"])
