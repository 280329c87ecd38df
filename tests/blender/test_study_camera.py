"""The user study's camera and timing, checked with Blender's own projection
(bpy_extras.object_utils.world_to_camera_view), on the default character and, when
../shared/data is there, on a real skinned humanoid (CesiumMan):
  - front view: the character's left shoulder is on the image's right;
  - the hips are in the bottom 30 % of the frame, the head joint and every vertex above the hips
    inside it, at 4:3, 16:9 and 3:4;
  - with both arms hanging straight down (posed along the image's downward vertical), the
    wrists and every vertex skinned mostly to a hand are inside the frame;
  - with both arms stretched straight out sideways (upper arm and forearm posed along the image's
    horizontal), every vertex above the hips is still inside the frame;
  - the retargeted animation imported by render_study.py is keyed at the study's rate from frame 0
    (video frame k shows the clip at k / fps), also for a clip at another rate.
Run: blender -b --factory-startup --python-exit-code 1 --python THIS."""
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile

import bpy
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Matrix

SOURCE = pathlib.Path(os.environ.get("GESTUREGEN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ["GESTUREGEN_CLI"]
SHARED = pathlib.Path(os.environ.get("GESTUREGEN_SHARED_DATA", SOURCE.parent / "shared" / "data"))
sys.path.insert(0, str(SOURCE / "scripts"))
import render_study  # noqa: E402
import study_camera  # noqa: E402

STUDY_FPS = 15
tmp = pathlib.Path(tempfile.mkdtemp(prefix="gesturegen-blender-study-camera-"))


def cli(*args):
    result = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stdout


def make_clip(path, frames, fps):
    subprocess.run(["python3", str(SOURCE / "tests" / "tools" / "make_test_clip.py"),
                    str(path), "--frames", str(frames)], check=True)
    clip = json.loads(path.read_text())
    clip["fps"] = fps
    path.write_text(json.dumps(clip))
    return path


def load(rig, clip, name, bone_map="auto"):
    glb = tmp / f"{name}.glb"
    cli("retarget", "--clip", clip, "--rig", rig, "--bonemap", bone_map, "--out", glb, "--fps", STUDY_FPS,
        "--name", name)
    bone_map_path = tmp / f"{name}.bonemap.json"
    cli("rig", "inspect", rig, "--bonemap", bone_map, "--bonemap-out", bone_map_path)
    scene = render_study.empty_scene()
    render_study.set_frame_rate(scene, STUDY_FPS)
    armature, meshes = render_study.import_character(glb, name)
    return bpy.context.scene, armature, meshes, json.loads(bone_map_path.read_text())


def projected(scene, camera, point):
    p = world_to_camera_view(scene, camera, point)
    return p.x, p.y, p.z


def world(armature, name):
    return armature.matrix_world @ armature.pose.bones[name].head


def posed_vertices(meshes, only=None):
    """World positions of the posed meshes' vertices; `only`: {mesh name: vertex indices}."""
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    points = []
    for mesh_object in meshes:
        evaluated = mesh_object.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        keep = None if only is None else only.get(mesh_object.name, set())
        points += [evaluated.matrix_world @ v.co for v in mesh.vertices if keep is None or v.index in keep]
        evaluated.to_mesh_clear()
    return points


def hand_vertices(armature, meshes, names):
    """{mesh name: indices of the vertices whose largest skin weight is a wrist or a bone below it}."""
    hand_bones = study_camera.descendants(armature, names["l_wrist"]) | study_camera.descendants(armature, names["r_wrist"])
    found = {}
    for mesh_object in meshes:
        groups = {g.index: g.name for g in mesh_object.vertex_groups}
        found[mesh_object.name] = {
            v.index for v in mesh_object.data.vertices
            if v.groups and groups.get(max(v.groups, key=lambda g: g.weight).group) in hand_bones}
    return found


def rest_pose(armature):
    for pose_bone in armature.pose.bones:
        pose_bone.matrix_basis = Matrix.Identity(4)


def stretch_arm_sideways(armature, names, side, direction_world):
    """Poses upper arm and forearm so shoulder→elbow and elbow→wrist point along the direction
    (world), the hand following the forearm as in the rest pose."""
    to_armature = armature.matrix_world.inverted().to_3x3()
    direction = (to_armature @ direction_world).normalized()
    chain = [names[f"{side}_shoulder"], names[f"{side}_elbow"], names[f"{side}_wrist"]]
    for bone_name, child_name in zip(chain, chain[1:]):
        pose_bone = armature.pose.bones[bone_name]
        bpy.context.view_layer.update()
        current = pose_bone.matrix.copy()
        now = (armature.pose.bones[child_name].head - pose_bone.head)
        turn = now.rotation_difference(direction).to_matrix().to_4x4()
        head = Matrix.Translation(pose_bone.head)
        pose_bone.matrix = head @ turn @ Matrix.Translation(-pose_bone.head) @ current
    bpy.context.view_layer.update()


def check_rig(label, rig, clip, bone_map="auto"):
    scene, armature, meshes, bone_map = load(rig, clip, label, bone_map)
    names = {j: study_camera.bone_name(a) for j, a in bone_map["joints"].items() if a}
    action = armature.animation_data.action
    clip_doc = json.loads(clip.read_text())
    # retarget --fps keys k / fps over the clip's span: the last whole study frame inside it.
    expected_end = math.floor((len(clip_doc["dir_vecs"]) - 1) / clip_doc["fps"] * STUDY_FPS + 1e-9)
    start, end = action.frame_range
    assert abs(start) < 1e-3 and abs(end - expected_end) < 1e-2, (label, action.frame_range, expected_end)
    armature.animation_data.action = None  # measure in the rest pose, then with the arms out
    rest_pose(armature)
    spine_bone = armature.data.bones[names["spine"]]
    hips_name = spine_bone.parent.name if spine_bone.parent else spine_bone.name
    hand_vertex_indices = hand_vertices(armature, meshes, names)
    for width, height in ((320, 240), (1280, 720), (240, 320)):
        scene.render.resolution_x, scene.render.resolution_y = width, height
        for old in [o for o in scene.objects if o.type == "CAMERA"]:
            bpy.data.objects.remove(old)
        camera, _ = study_camera.add_upper_body_camera(scene, armature, meshes, bone_map, width / height)
        bpy.context.view_layer.update()
        hips = projected(scene, camera, world(armature, hips_name))
        head = projected(scene, camera, world(armature, names["head"]))
        left, right = (projected(scene, camera, world(armature, names[j])) for j in ("l_shoulder", "r_shoulder"))
        assert left[0] > right[0], (label, "not a front view", left, right)
        assert 0.0 <= hips[1] <= 0.3, (label, width, height, "hips", hips)
        assert hips[1] < head[1] < 1.0 and 0 < head[0] < 1, (label, width, height, "head", head)
        camera_up = camera.matrix_world.to_3x3().col[1]
        hip_level = world(armature, hips_name).dot(camera_up)

        def above_hips_inside(pose):
            points = [p for p in posed_vertices(meshes) if p.dot(camera_up) >= hip_level]
            outside = [projected(scene, camera, p) for p in points]
            outside = [p for p in outside if not (0 <= p[0] <= 1 and 0 <= p[1] <= 1 and p[2] > 0)]
            assert not outside, (label, width, height, pose, len(outside), outside[:3])
            return len(points)

        count = above_hips_inside("rest")
        image_right = camera.matrix_world.to_3x3().col[0]
        stretch_arm_sideways(armature, names, "l", image_right)   # the character's left: image right
        stretch_arm_sideways(armature, names, "r", -image_right)
        wrists = [projected(scene, camera, world(armature, names[j])) for j in ("l_wrist", "r_wrist")]
        elbows = [projected(scene, camera, world(armature, names[j])) for j in ("l_elbow", "r_elbow")]
        shoulders = [projected(scene, camera, world(armature, names[j])) for j in ("l_shoulder", "r_shoulder")]
        sideways = (wrists[0][0] > elbows[0][0] > shoulders[0][0] and wrists[1][0] < elbows[1][0] < shoulders[1][0]
                    and all(abs(w[1] - s[1]) < 0.02 for w, s in zip(wrists, shoulders)))
        assert sideways, (label, "the arms are not out sideways", wrists, elbows, shoulders)
        above_hips_inside("arms out")
        rest_pose(armature)
        image_up = camera.matrix_world.to_3x3().col[1]
        stretch_arm_sideways(armature, names, "l", -image_up)  # both arms hang straight down
        stretch_arm_sideways(armature, names, "r", -image_up)
        hanging = [projected(scene, camera, world(armature, names[j])) for j in ("l_wrist", "r_wrist")]
        hand_points = [projected(scene, camera, p) for p in posed_vertices(meshes, hand_vertex_indices)]
        outside = [p for p in hanging + hand_points if not (0 <= p[0] <= 1 and 0 <= p[1] <= 1 and p[2] > 0)]
        assert hand_points and not outside, (label, width, height, "hanging hands", len(hand_points), outside[:3])
        rest_pose(armature)
        print(f"{label} {width}x{height}: hips at {hips[1]:.3f} of the height, head joint at {head[1]:.3f}, "
              f"wrists out at x {wrists[1][0]:.3f} / {wrists[0][0]:.3f}, hanging at y {hanging[1][1]:.3f} / "
              f"{hanging[0][1]:.3f}; {count} vertices above the hips inside")


check_rig("default", SOURCE / "assets" / "rigs" / "default.glb", make_clip(tmp / "a.clip.json", 30, 15))
check_rig("default_30fps_clip", SOURCE / "assets" / "rigs" / "default.glb", make_clip(tmp / "b.clip.json", 40, 30))
cesium = SHARED / "rigs" / "cesium_man.gltf"
if cesium.exists():
    # Its nodes are unnamed: the joints by node index, as in tests/integration/test_retarget_cli.py.
    cesium_map = tmp / "cesium.bonemap.json"
    cesium_map.write_text(json.dumps({"format": "gesturegen-bonemap", "version": 1, "joints": {
        "spine": "#11", "neck": "#19", "nose": None, "head": "#20", "l_shoulder": "#16", "l_elbow": "#17",
        "l_wrist": "#18", "r_shoulder": "#13", "r_elbow": "#14", "r_wrist": "#15"}}))
    check_rig("cesium_man", cesium, make_clip(tmp / "c.clip.json", 30, 15), cesium_map)
else:
    print(f"skipped CesiumMan: {cesium} is not there")
print("ok")
