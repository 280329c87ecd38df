"""The gesture dictionary's operators (docs/dictionary.md, "In Blender"): Add Gesture turns a
frame range of the active armature's animation into an entry, through the same bone map Generate
retargets with (the posed bones' heads are the ted10 joints, as gesturegen.retarget reads them);
Preview keys an entry on the armature as Generate keys a clip (its own Action is kept, with a fake
user) and plays it; Remove Gesture, Save Dictionary and Load Dictionary edit the list the .blend
keeps. Every change is an undo step."""
import os
import tempfile

import bpy
from bpy_extras.io_utils import ExportHelper, ImportHelper

from . import dictionary_store, native, op_generate, rig_description

_ENTRY_FPS = 15.0


def _rest_body_axes(armature, bonemap):
    """Columns left, up, forward of the armature's rest pose, in armature space: the axes
    retargeting maps the dataset frame onto (up: spine → neck; left: the shoulder line made
    perpendicular to it)."""
    import numpy as np

    head = {joint: np.array(armature.data.bones[bone].head_local) for joint, bone in bonemap.items() if bone}
    up = head["neck"] - head["spine"]
    up /= np.linalg.norm(up)
    left = head["l_shoulder"] - head["r_shoulder"]
    left -= up * left.dot(up)
    left /= np.linalg.norm(left)
    return np.column_stack([left, up, np.cross(left, up)])


def _posed_joints(scene, armature, bonemap, first, last):
    """(joints (frames, 10, 3), head_tops (frames, 3)) at 15 fps over scene frames first..last
    (inclusive), in the rig's rest body axes (left, up, forward): so the module's body frame is
    the one retargeting uses and the entry played back on this rig gives back its keys. The
    scene's frame is put back afterwards."""
    import numpy as np

    fps = scene.render.fps / scene.render.fps_base
    count = int((last - first) * _ENTRY_FPS / fps + 1e-6) + 1
    order = ("spine", "neck", "nose", "head", "l_shoulder", "l_elbow", "l_wrist", "r_shoulder", "r_elbow", "r_wrist")
    pose = armature.pose.bones
    joints = np.full((count, 10, 3), np.nan)
    head_tops = np.zeros((count, 3))
    current = scene.frame_current
    try:
        for k in range(count):
            t = first + k * fps / _ENTRY_FPS
            scene.frame_set(int(t), subframe=t - int(t))
            for j, name in enumerate(order):
                bone = bonemap.get(name)
                if bone:
                    joints[k, j] = pose[bone].head
            top = bonemap.get("head") or bonemap.get("nose") or bonemap.get("neck")
            head_tops[k] = pose[top].tail
    finally:
        scene.frame_set(current)
    to_body = _rest_body_axes(armature, bonemap).T  # armature space → (left, up, forward)
    return joints @ to_body.T, head_tops @ to_body.T


def _entry_index(operator, settings):
    """The entry an operator's `index` names (−1: the list's selected one), or None after
    reporting that there is no such entry."""
    index = operator.index if operator.index >= 0 else settings.dictionary_index
    if 0 <= index < len(settings.dictionary):
        return index
    operator.report({"ERROR"}, f"there is no gesture {index} in the dictionary")
    return None


class GESTUREGEN_OT_dictionary_add_gesture(bpy.types.Operator):
    """Add the active armature's motion over a frame range as a gesture for a phrase"""

    bl_idname = "gesturegen.dictionary_add_gesture"
    bl_label = "Add Gesture"
    bl_options = {"REGISTER", "UNDO"}

    phrase: bpy.props.StringProperty(name="Phrase")
    frame_first: bpy.props.IntProperty(name="First frame")
    frame_last: bpy.props.IntProperty(name="Last frame")
    stroke_frame: bpy.props.IntProperty(name="Stroke frame", description="The scene frame that lands on the word's onset")
    hand: bpy.props.EnumProperty(name="Hand", items=dictionary_store.HANDS, default="both")
    bonemap: bpy.props.StringProperty(name="Bone map", default="AUTO")

    def execute(self, context):
        try:
            return self._run(context)
        except native.input_error_types() as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}

    def _run(self, context):
        armature = context.active_object
        if armature is None or armature.type != "ARMATURE":
            raise ValueError("the active object must be an armature: the one whose motion is the gesture")
        if not self.phrase.strip():
            raise ValueError("Phrase: give the words that are to play the gesture")
        if not self.frame_first <= self.stroke_frame <= self.frame_last:
            raise ValueError(f"Stroke frame {self.stroke_frame} lies outside frames {self.frame_first}–{self.frame_last}")
        scene = context.scene
        fps = scene.render.fps / scene.render.fps_base
        gesturegen = native.module()
        bonemap_choice = op_generate.bonemap_argument(self.bonemap)
        bonemap = op_generate.used_bonemap(gesturegen, rig_description.describe(armature), bonemap_choice)
        joints, head_tops = _posed_joints(scene, armature, bonemap, self.frame_first, self.frame_last)
        dir_vecs = gesturegen.dir_vecs_from_posed_joints(joints, head_tops)
        stroke = int(round((self.stroke_frame - self.frame_first) * _ENTRY_FPS / fps))
        action = armature.animation_data.action if armature.animation_data else None
        source = {"kind": "blender", "armature": armature.name, "action": action.name if action else None,
                  "frames": [self.frame_first, self.frame_last + 1], "stroke": self.stroke_frame, "fps": fps,
                  "bone_map": bonemap_choice}
        staging = gesturegen.GestureDictionary()  # the module checks the entry before the list changes
        staging.add(self.phrase, dir_vecs, stroke=min(stroke, len(dir_vecs) - 1), hand=self.hand, source=source)
        entries = scene.gesturegen.dictionary
        dictionary_store.append_entry(entries, staging.entries[0])
        scene.gesturegen.dictionary_index = len(entries) - 1
        self.report({"INFO"}, f"gesturegen: gesture '{self.phrase}' added, {len(dir_vecs)} frames at 15 fps")
        return {"FINISHED"}


class GESTUREGEN_OT_dictionary_remove_gesture(bpy.types.Operator):
    """Remove the selected gesture from the dictionary"""

    bl_idname = "gesturegen.dictionary_remove_gesture"
    bl_label = "Remove Gesture"
    bl_options = {"REGISTER", "UNDO"}

    index: bpy.props.IntProperty(name="Entry", default=-1, description="-1: the selected one")

    def execute(self, context):
        settings = context.scene.gesturegen
        index = _entry_index(self, settings)
        if index is None:
            return {"CANCELLED"}
        settings.dictionary.remove(index)
        settings.dictionary_index = min(index, len(settings.dictionary) - 1)
        return {"FINISHED"}


class GESTUREGEN_OT_dictionary_preview(bpy.types.Operator):
    """Key the selected gesture on the active armature and play it (the armature's own Action is kept)"""

    bl_idname = "gesturegen.dictionary_preview"
    bl_label = "Preview Gesture"
    bl_options = {"REGISTER", "UNDO"}

    index: bpy.props.IntProperty(name="Entry", default=-1, description="-1: the selected one")
    bonemap: bpy.props.StringProperty(name="Bone map", default="AUTO")

    def execute(self, context):
        settings = context.scene.gesturegen
        index = _entry_index(self, settings)
        if index is None:
            return {"CANCELLED"}
        entry = settings.dictionary[index]
        gesturegen = native.module()
        with tempfile.TemporaryDirectory(prefix="gesturegen-preview-") as folder:
            clip = os.path.join(folder, "preview.clip.json")
            gesturegen.write_clip(clip, dictionary_store.motion_of(entry), fps=15.0, frame="dataset")
            result = bpy.ops.gesturegen.generate(clip_path=clip, bonemap=self.bonemap)
        if result != {"FINISHED"}:
            return result
        scene = context.scene
        scene.frame_set(scene.frame_start)
        if context.screen is not None and not context.screen.is_animation_playing:
            bpy.ops.screen.animation_play()
        self.report({"INFO"}, f"gesturegen: previewing '{entry.phrase}' ({entry.frame_count} frames at 15 fps)")
        return {"FINISHED"}


class GESTUREGEN_OT_dictionary_save(bpy.types.Operator, ExportHelper):
    """Save the scene's gesture dictionary to a .dict.json file"""

    bl_idname = "gesturegen.dictionary_save"
    bl_label = "Save Dictionary"
    filename_ext = ".dict.json"
    filter_glob: bpy.props.StringProperty(default="*.dict.json", options={"HIDDEN"})

    def execute(self, context):
        try:
            gesturegen = native.module()
            dictionary_store.to_dictionary(gesturegen, context.scene.gesturegen.dictionary).write(self.filepath)
        except native.input_error_types() as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self.report({"INFO"}, f"gesturegen: dictionary saved to {self.filepath}")
        return {"FINISHED"}


class GESTUREGEN_OT_dictionary_load(bpy.types.Operator, ImportHelper):
    """Load a .dict.json file as the scene's gesture dictionary (replacing its entries)"""

    bl_idname = "gesturegen.dictionary_load"
    bl_label = "Load Dictionary"
    bl_options = {"REGISTER", "UNDO"}
    filter_glob: bpy.props.StringProperty(default="*.dict.json", options={"HIDDEN"})

    def execute(self, context):
        try:
            dictionary = native.module().read_dictionary(bpy.path.abspath(self.filepath))
        except native.input_error_types() as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        dictionary_store.from_dictionary(context.scene.gesturegen.dictionary, dictionary)
        context.scene.gesturegen.dictionary_index = 0
        return {"FINISHED"}
