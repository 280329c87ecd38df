"""Writes retargeted rotations as an Action: one quaternion F-curve per channel (w, x, y, z =
rotation_quaternion[0..3]) on each mapped pose bone, LINEAR keys at consecutive scene frames,
filled with keyframe_points.foreach_set (no per-key Python loop). The curves go into the
armature's slot's channel bag where Actions are slotted (4.4+), else into Action.fcurves
(compat.assign_new_action)."""
import numpy as np

from . import compat

ACTION_TAG = "gesturegen"          # custom property marking actions this add-on made
_LINEAR = 1                        # KeyframePoint.interpolation enum value of 'LINEAR'


def replace_action(armature_object, name):
    """A fresh, empty Action assigned to the armature; returns compat.ActionKeys to fill it. A previous gesturegen action only this
    armature used is removed first (so the new one keeps the plain name); any other action is
    only unassigned, never deleted, and gets a fake user so saving the file keeps it."""
    import bpy

    animation = armature_object.animation_data or armature_object.animation_data_create()
    old = animation.action
    if old is not None:
        animation.action = None
        if old.get(ACTION_TAG) and old.users == 0:
            bpy.data.actions.remove(old)
        elif not old.get(ACTION_TAG) and old.users == 0:
            old.use_fake_user = True  # the user's own action: keep it through save and reload
    keys = compat.assign_new_action(animation, armature_object, name)
    keys.action[ACTION_TAG] = True
    return keys


def write_rotations(keys, armature_object, rotations, start_frame, progress=None):
    """keys: replace_action's. rotations: {bone name: (frames, 4) w-first quaternions}. Returns the keyframe count per
    curve. `progress(i)` is called after each bone."""
    frames = None
    for i, (bone_name, quaternions) in enumerate(rotations.items()):
        pose_bone = armature_object.pose.bones[bone_name]
        pose_bone.rotation_mode = "QUATERNION"
        quaternions = np.asarray(quaternions, dtype=np.float32)
        frames = quaternions.shape[0]
        times = start_frame + np.arange(frames, dtype=np.float32)
        data_path = pose_bone.path_from_id("rotation_quaternion")
        for channel in range(4):
            curve = keys.new_fcurve(data_path, channel, bone_name)
            curve.keyframe_points.add(frames)
            co = np.empty(2 * frames, dtype=np.float32)
            co[0::2] = times
            co[1::2] = quaternions[:, channel]
            curve.keyframe_points.foreach_set("co", co)
            curve.keyframe_points.foreach_set("interpolation", np.full(frames, _LINEAR, dtype=np.int32))
            curve.update()
        if progress:
            progress(i + 1)
    return frames or 0
