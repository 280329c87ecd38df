"""An armature as the plain rig description gesturegen.retarget() takes:
{"name", "names", "parents", "matrices"[, "mesh"]}, with `matrices` the bones' rest matrices in
ARMATURE space (Bone.matrix_local: columns = the bone's X, Y (head → tail), Z axes, last column =
head), row-major (m[row][col]) as numpy's (bones, 4, 4) indexing reads them. Nothing is converted:
the retargeting reads the body's up and left from this rest pose, so Blender's Z-up, −Y-facing
armature space is used as it is, and so are the returned rotations (pose-bone space).

"mesh" (when the armature deforms meshes) is the skinned body the retargeting's torso volume is
fitted to, so forearms and hands stay out of it: rest-pose vertex positions in armature space (the
mesh's own undeformed coordinates through its object matrix and the armature's inverse), and per
vertex the four heaviest vertex groups that name a described bone, as indices into "names".

A control rig (Rigify) is described by its DEFORM skeleton (`deform_only=True`): the bones with
use_deform, each parented to its nearest deform ancestor. A generated Rigify rig hangs its deform
chains from ORG- and MCH- bones (DEF-upper_arm.L's parent is ORG-shoulder.L), so an ancestor that is
not a deform bone stands for its deform twin (ORG-x or MCH-x → DEF-x) when the rig has one."""
import numpy as np

_TWIN_PREFIXES = ("ORG-", "MCH-")
_MESH_VERTEX_LIMIT = 40000  # more: every k-th vertex (the torso fit needs a few thousand)


def describe(armature_object, deform_only=False, with_mesh=False):
    bones = armature_object.data.bones
    count = len(bones)
    flat = np.empty(count * 16, dtype=np.float32)
    # foreach_get hands matrices over in Blender's memory order, column-major: transpose.
    bones.foreach_get("matrix_local", flat)
    matrices = flat.reshape(count, 4, 4).transpose(0, 2, 1).astype(np.float64)
    if deform_only:
        keep = [i for i, bone in enumerate(bones) if bone.use_deform]
        names = [bones[i].name for i in keep]
        parents = [_deform_parent(bones[i], set(names)) for i in keep]
        matrices = matrices[keep]
    else:
        names = [bone.name for bone in bones]
        parents = [bone.parent.name if bone.parent else None for bone in bones]
    description = {
        "name": f"armature '{armature_object.name}'",
        "names": names,
        "parents": parents,
        "matrices": matrices,
    }
    if with_mesh:
        mesh = skinned_mesh(armature_object, names)
        if mesh is not None:
            description["mesh"] = mesh
    return description


def _deform_parent(bone, deform_names):
    """The nearest ancestor that is a deform bone, or whose deform twin is (not the bone itself)."""
    ancestor = bone.parent
    while ancestor is not None:
        if ancestor.name in deform_names and ancestor.name != bone.name:
            return ancestor.name
        for prefix in _TWIN_PREFIXES:
            if ancestor.name.startswith(prefix):
                twin = "DEF-" + ancestor.name[len(prefix):]
                if twin in deform_names and twin != bone.name:
                    return twin
        ancestor = ancestor.parent
    return None


def deformed_meshes(armature_object, view_layer_objects):
    """The mesh objects an Armature modifier binds to this armature."""
    return [obj for obj in view_layer_objects
            if obj.type == "MESH" and any(m.type == "ARMATURE" and m.object == armature_object
                                          for m in obj.modifiers)]


def skinned_mesh(armature_object, names):
    """{"positions": (n, 3), "joints": (n, 4) int, "weights": (n, 4)} of every mesh the armature
    deforms, or None when there is none. Positions: armature space, rest pose."""
    import bpy

    index_of = {name: i for i, name in enumerate(names)}
    to_armature = np.array(armature_object.matrix_world.inverted(), dtype=np.float64)
    positions, joints, weights = [], [], []
    for obj in deformed_meshes(armature_object, bpy.context.view_layer.objects):
        mesh = obj.data
        group_bone = [index_of.get(group.name, -1) for group in obj.vertex_groups]
        if not any(b >= 0 for b in group_bone):
            continue
        n = len(mesh.vertices)
        step = max(1, -(-n // _MESH_VERTEX_LIMIT))
        co = np.empty(n * 3, dtype=np.float64)
        mesh.vertices.foreach_get("co", co)
        co = co.reshape(n, 3)[::step]
        matrix = to_armature @ np.array(obj.matrix_world, dtype=np.float64)
        positions.append(co @ matrix[:3, :3].T + matrix[:3, 3])
        j = np.full((len(co), 4), -1, dtype=np.int64)
        w = np.zeros((len(co), 4), dtype=np.float64)
        vertices = mesh.vertices
        for row, index in enumerate(range(0, n, step)):
            influences = sorted(((g.weight, group_bone[g.group]) for g in vertices[index].groups
                                 if g.group < len(group_bone) and group_bone[g.group] >= 0 and g.weight > 0),
                                reverse=True)[:4]
            for k, (weight, bone) in enumerate(influences):
                j[row, k], w[row, k] = bone, weight
        joints.append(j)
        weights.append(w)
    if not positions:
        return None
    return {"positions": np.concatenate(positions), "joints": np.concatenate(joints),
            "weights": np.concatenate(weights)}
