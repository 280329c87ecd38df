"""The user study's fixed camera (docs/user_study.md), used by render_study.py inside Blender.

The framing is derived from the character itself, so it fits the default character and any
.glb/.gltf rig without numbers tuned to one of them:
  - the body frame comes from the rest pose of the joints the retargeting uses (the bone map that
    `gesturegen rig inspect --bonemap-out` writes): up = spine→neck, left = r_shoulder→l_shoulder
    made orthogonal to up, forward = left × up (the way the character faces, whatever its axes);
  - the camera is orthographic, looks at the character's front, and its image axes are the body's
    left (image right, as a listener facing the speaker sees it) and up;
  - vertically: from a little below the lower of the hips (the spine bone's parent, where the
    thighs hang) and the hands of arms hanging straight down (each shoulder minus upper arm +
    forearm + hand), to the top of the mesh in the rest pose a little above, so a speaker's hands
    at rest by the thighs stay in the picture;
  - horizontally: both arms stretched straight out sideways fit, each reaching from its shoulder
    by upper arm + forearm + hand, the hand's length measured on the mesh (the farthest vertex
    skinned mostly to the hand or its fingers);
  - when the image's aspect leaves room, the spare height goes above the head (the hanging hands
    stay at the bottom), which is where the stick-figure overlay sits.
All of it is measured on the rest pose, so every condition gets the same camera.
"""
import bpy
from mathutils import Matrix, Vector

HIP_MARGIN = 0.08     # below the hips, × the hips-to-head-top height
HAND_MARGIN = 0.03    # below the hanging hands, × the same height
TOP_MARGIN = 0.05     # above the head, × the same height
SIDE_MARGIN = 0.05    # beyond the outstretched hands, × the half width
HAND_PER_FOREARM = 0.75  # a human hand's length per forearm length, when the mesh gives no hand


def bone_name(address):
    """A bone-map address as Blender's glTF importer names the bone: node names stay, unnamed
    nodes ("#11" in our bone maps) become "Node_11"."""
    return f"Node_{address[1:]}" if address.startswith("#") and address[1:].isdigit() else address


def rest_world(armature, name):
    bone = armature.data.bones.get(name)
    if bone is None:
        raise RuntimeError(f"bone map: bone '{name}' is not in the imported armature "
                           f"(it has {', '.join(b.name for b in armature.data.bones)})")
    return armature.matrix_world @ bone.head_local


def rest_pose_vertices(armature, meshes):
    """World positions of the meshes' vertices deformed by the armature's rest pose (the pose the
    joints are measured in), each with its vertex group weights."""
    saved = armature.data.pose_position
    armature.data.pose_position = "REST"
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    vertices = []
    for mesh_object in meshes:
        evaluated = mesh_object.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        groups = {g.index: g.name for g in mesh_object.vertex_groups}
        original = mesh_object.data.vertices
        same_topology = len(original) == len(mesh.vertices)
        for i, v in enumerate(mesh.vertices):
            weights = {groups[g.group]: g.weight for g in original[i].groups if g.group in groups} if same_topology else {}
            vertices.append((evaluated.matrix_world @ v.co, weights))
        evaluated.to_mesh_clear()
    armature.data.pose_position = saved
    bpy.context.view_layer.update()
    return vertices


def descendants(armature, name):
    bone = armature.data.bones[name]
    return {name} | {child.name for child in bone.children_recursive}


def hand_length(armature, vertices, wrist, forearm_length):
    """The farthest rest-pose vertex from the wrist among those skinned mostly to the hand or its
    fingers; a human proportion of the forearm when the mesh has none."""
    hand_bones = descendants(armature, wrist)
    wrist_position = rest_world(armature, wrist)
    reach = 0.0
    for position, weights in vertices:
        if weights and max(weights, key=weights.get) in hand_bones:
            reach = max(reach, (position - wrist_position).length)
    return reach if reach > 0 else HAND_PER_FOREARM * forearm_length


def upper_body_view(armature, meshes, bone_map):
    """The framing in the body frame: dict with origin (the spine joint), left, up, forward
    (unit vectors) and the extents along left (s) and up (t) relative to the origin."""
    names = {joint: bone_name(address) for joint, address in bone_map["joints"].items() if address}
    joint = {j: rest_world(armature, n) for j, n in names.items()}
    spine = joint["spine"]
    up = (joint["neck"] - spine).normalized()
    across = joint["l_shoulder"] - joint["r_shoulder"]
    left = (across - across.dot(up) * up).normalized()
    forward = left.cross(up)
    spine_bone = armature.data.bones[names["spine"]]
    hips = armature.matrix_world @ spine_bone.parent.head_local if spine_bone.parent else spine
    vertices = rest_pose_vertices(armature, meshes)
    if not vertices:
        raise RuntimeError("the character has no mesh vertices to frame")

    def s(p):
        return (p - spine).dot(left)

    def t(p):
        return (p - spine).dot(up)

    hip_t = t(hips)
    head_top_t = max(t(p) for p, _ in vertices)
    height = head_top_t - hip_t
    if not height > 0:
        raise RuntimeError("the character's mesh does not reach above its hips")
    top = head_top_t + TOP_MARGIN * height
    extremes, hanging = [], []
    for side, sign in (("l", 1.0), ("r", -1.0)):
        shoulder, elbow, wrist = joint[f"{side}_shoulder"], joint[f"{side}_elbow"], joint[f"{side}_wrist"]
        forearm = (wrist - elbow).length
        reach = (elbow - shoulder).length + forearm + hand_length(armature, vertices, names[f"{side}_wrist"], forearm)
        extremes.append(s(shoulder) + sign * reach)
        hanging.append(t(shoulder) - reach)
    bottom = min(hip_t - HIP_MARGIN * height, min(hanging) - HAND_MARGIN * height)
    body_s = [s(p) for p, _ in vertices if t(p) >= bottom]  # the mesh itself (a wide costume)
    right_edge, left_edge = min(extremes + body_s), max(extremes + body_s)
    half_width = (left_edge - right_edge) / 2 * (1 + SIDE_MARGIN)
    return {"origin": spine, "left": left, "up": up, "forward": forward, "hip_t": hip_t,
            "head_top_t": head_top_t, "bottom": bottom, "top": top,
            "centre_s": (left_edge + right_edge) / 2, "half_width": half_width}


def add_upper_body_camera(scene, armature, meshes, bone_map, aspect):
    """Adds the study camera (orthographic, in front of the character) and makes it the scene's."""
    view = upper_body_view(armature, meshes, bone_map)
    view_w = max(2 * view["half_width"], (view["top"] - view["bottom"]) * aspect)
    view_h = view_w / aspect
    centre_t = view["bottom"] + view_h / 2  # spare height goes above the head
    extent = max(view_w, view_h)
    camera_data = bpy.data.cameras.new("study camera")
    camera_data.type = "ORTHO"
    camera_data.sensor_fit = "AUTO"  # ortho_scale spans the image's larger side
    camera_data.ortho_scale = view_w if aspect >= 1 else view_h
    camera_data.clip_start = 0.01 * extent
    camera_data.clip_end = 10.0 * extent
    camera = bpy.data.objects.new("study camera", camera_data)
    scene.collection.objects.link(camera)
    centre = view["origin"] + view["centre_s"] * view["left"] + centre_t * view["up"]
    camera.location = centre + 3.0 * extent * view["forward"]
    # Camera axes: x = the body's left (image right), y = up, z = forward (it looks along −z).
    rotation = Matrix((view["left"], view["up"], view["forward"])).transposed()
    camera.rotation_euler = rotation.to_euler()
    scene.camera = camera
    return camera, view
