"""An armature as the plain rig description gesturegen.retarget() takes:
{"name", "names", "parents", "matrices"}, with `matrices` the bones' rest matrices in ARMATURE
space (Bone.matrix_local: columns = the bone's X, Y (head → tail), Z axes, last column = head),
row-major (m[row][col]) as numpy's (bones, 4, 4) indexing reads them. Nothing is converted: the
retargeting reads the body's up and left from this rest pose, so Blender's Z-up, −Y-facing
armature space is used as it is, and so are the returned rotations (pose-bone space)."""
import numpy as np


def describe(armature_object):
    bones = armature_object.data.bones
    count = len(bones)
    flat = np.empty(count * 16, dtype=np.float32)
    # foreach_get hands matrices over in Blender's memory order, column-major: transpose.
    bones.foreach_get("matrix_local", flat)
    matrices = flat.reshape(count, 4, 4).transpose(0, 2, 1).astype(np.float64)
    return {
        "name": f"armature '{armature_object.name}'",
        "names": [bone.name for bone in bones],
        "parents": [bone.parent.name if bone.parent else None for bone in bones],
        "matrices": matrices,
    }
