"""Bone tails that lie inside the character. glTF stores only joints (a bone's head); Blender's
importer guesses each tail along one of the joint node's axes, so on the default character's
A-pose arms the bones point sideways out of the body. Here, in armature space: a bone with
children ends at the head of the child its chain continues into (the one straightest ahead of
the parent → bone direction: the spine's neck, not a clavicle; for the root, the child with the
most descendants: the spine, not a leg), and a bone without children (hand, head, toe)
ends past the middle of the vertices weighted to it, 1.5 × (their weighted centroid − its head),
which keeps it in its own part of the mesh. Rolls are re-aligned so each bone's Z axis stays
as close as it can to where it was: only where the bones are drawn changes, not how the rig
deforms (the mesh is bound in this rest pose either way)."""
import bpy
import numpy as np


def _weighted_centroids(armature, meshes):
    """{bone name: (armature-space centroid of the vertices weighted to it, total weight)}."""
    to_armature = armature.matrix_world.inverted()
    sums = {}
    for mesh in meshes:
        names = {group.index: group.name for group in mesh.vertex_groups}
        transform = to_armature @ mesh.matrix_world
        for vertex in mesh.data.vertices:
            position = np.array(transform @ vertex.co)
            for element in vertex.groups:
                name = names.get(element.group)
                if name and element.weight > 0.0:
                    total, weight = sums.get(name, (np.zeros(3), 0.0))
                    sums[name] = (total + element.weight * position, weight + element.weight)
    return {name: total / weight for name, (total, weight) in sums.items() if weight > 0}


def _continuation(bone):
    """The child edit bone the chain goes on into."""
    if bone.parent is None or len(bone.children) == 1:
        return max(bone.children, key=lambda c: len(c.children_recursive))
    ahead = np.array(bone.head) - np.array(bone.parent.head)
    ahead /= max(np.linalg.norm(ahead), 1e-9)

    def straightness(child):
        offset = np.array(child.head) - np.array(bone.head)
        return offset.dot(ahead) / max(np.linalg.norm(offset), 1e-9)

    return max(bone.children, key=straightness)


def fit_tails(context, armature, meshes):
    """Moves the tails of `armature` (an object in the view layer) as the module says. Returns the
    number of bones changed."""
    centroids = _weighted_centroids(armature, meshes)
    previous_active = context.view_layer.objects.active
    previous_mode = armature.mode
    context.view_layer.objects.active = armature
    bpy.ops.object.mode_set(mode="EDIT")
    try:
        changed = 0
        for bone in armature.data.edit_bones:
            head = np.array(bone.head)
            if bone.children:
                tail = np.array(_continuation(bone).head)
            elif bone.name in centroids:
                tail = head + 1.5 * (centroids[bone.name] - head)
            else:
                continue
            if np.linalg.norm(tail - head) < 1e-4:  # a child at the same place: keep the guess
                continue
            z_axis = bone.z_axis.copy()
            bone.tail = tail.tolist()
            bone.align_roll(z_axis)
            changed += 1
    finally:
        bpy.ops.object.mode_set(mode=previous_mode if previous_mode != "EDIT" else "OBJECT")
        context.view_layer.objects.active = previous_active
    return changed
