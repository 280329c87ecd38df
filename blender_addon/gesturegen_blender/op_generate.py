"""bpy.ops.gesturegen.generate: speech (or an existing .clip.json) → a keyframed Action on the
active armature, the speech as a sound strip, the frame range set to the speech.

Time: the clip's frame k is at k / clip_fps seconds; it is resampled (slerp, in C++) to the
scene's rate fps = render.fps / render.fps_base, so scene frame start + i is at i / fps seconds.
The scene's fps is never changed.

A control rig (a generated Rigify rig, recognised by its own "rig_id" data, or a rig whose bone-map
file names its controls) is keyed on its FK controls, solved through Blender's evaluation of the
rig so the deform bones land where the clip says (control_rig.py); metarigs and deform-only rigs
are keyed on their bones directly."""
import json
import os
import tempfile
import time

import bpy

from . import (action_writer, assets, compat, control_rig, dictionary_store, native, preferences, rig_description,
               speech_strip, stored_clip)


def _file(path, what):
    """Absolute path of a user-given file (Blender's // relative paths allowed), or raises."""
    absolute = bpy.path.abspath(path)
    if not os.path.isfile(absolute):
        raise ValueError(f"{what} '{path}' does not exist or is not a file")
    return absolute


def _strip_sound(scene, name):
    """(the audio file of the scene's sound strip `name`, the frame where its sound's first sample
    plays), or raises. A strip trimmed at its start still starts its sound at frame_start."""
    editor = scene.sequence_editor
    strip = compat.sequencer_strips(editor).get(name) if editor else None
    if strip is None:
        raise ValueError(f"Sound strip '{name}' is not a strip of the scene's sequencer")
    if strip.type != "SOUND" or strip.sound is None:
        raise ValueError(f"Sound strip '{name}' is a {strip.type.lower()} strip, not a sound strip")
    if strip.sound.packed_file is not None:
        raise ValueError(f"Sound strip '{name}': its sound is packed into the .blend; unpack it "
                         "(File > External Data > Unpack Resources) to generate from it")
    audio = bpy.path.abspath(strip.sound.filepath, library=strip.sound.library)
    if not os.path.isfile(audio):
        raise ValueError(f"Sound strip '{name}': its sound file '{strip.sound.filepath}' does not exist")
    return audio, int(round(strip.frame_start))


def _model_path(context, given):
    if given:
        return bpy.path.abspath(given)
    prefs = preferences.get(context)
    if prefs and prefs.default_model_path:
        return bpy.path.abspath(prefs.default_model_path)
    return assets.demo_model()


def _clip_from_inputs(gesturegen, context, op):
    """(clip dict, audio path or None) from the operator's inputs."""
    if op.clip_path:
        path = _file(op.clip_path, "Clip")
        clip = gesturegen.read_clip(path)
        audio = None
        if clip.get("audio"):  # relative to the clip file
            audio = os.path.join(os.path.dirname(path), clip["audio"])
            if not os.path.isfile(audio):
                audio = None
        return clip, audio
    if not (op.audio_path or op.sound_strip or op.transcript_path or op.text):
        raise ValueError("nothing to generate from: give an audio file, a sound strip, a transcript, "
                         "typed text or a clip")
    if op.sound_strip and op.audio_path:
        raise ValueError("give an Audio file or a Sound strip, not both")
    strip_audio = _strip_sound(context.scene, op.sound_strip)[0] if op.sound_strip else None
    if not hasattr(gesturegen, "load_model"):
        raise ValueError("this gesturegen build has no generator (built without libtorch); "
                         "apply an existing clip with clip_path instead")
    model_path = _model_path(context, op.model_path)
    if model_path and not os.path.exists(model_path):
        raise ValueError(f"Model '{model_path}' does not exist")
    audio = _file(op.audio_path, "Audio") if op.audio_path else strip_audio
    transcript = _file(op.transcript_path, "Transcript") if op.transcript_path else None
    if transcript and not audio:
        raise ValueError("a transcript needs its audio file (or type the text to have it spoken)")
    script = None
    if audio and op.text and transcript:
        op.report({"WARNING"}, "audio and transcript given: the typed text is not used")
    elif audio and op.text:  # the typed text is the script of the audio: the module aligns it
        script = op.text
    # None: the module's default ($GESTUREGEN_MODEL, else the source tree's demo model).
    model = gesturegen.load_model(model_path)
    entries = context.scene.gesturegen.dictionary
    dictionary = dictionary_store.to_dictionary(gesturegen, entries) if op.use_dictionary and len(entries) else None
    if audio:
        # Real speech without a timed transcript is transcribed by the module (the script aligned,
        # or the words recognised); the timed words go beside the .blend for the user to correct.
        clip = model.generate(audio=audio, transcript=transcript, script=script,
                              words_path=_beside_blend("gesturegen_words", ".json"),
                              memory_strength=op.memory_strength, dictionary=dictionary)
        transcription = clip.get("transcription")
        if transcription:
            op.report({"INFO"}, f"gesturegen: words {transcription['method']} from the audio → "
                                f"{transcription['words_path']}: " + "; ".join(transcription["summary"]))
    else:  # the voice speaks the text; its WAV goes beside the .blend (or to the temp folder)
        clip = model.generate(text=op.text, wav_path=_beside_blend("gesturegen_speech", ".wav"),
                              memory_strength=op.memory_strength, dictionary=dictionary)
    report = clip["provenance"].get("gesture_dictionary")
    if report:
        played = ", ".join(f"'{p['phrase']}' at frame {p['stroke_frame']}" for p in report["played"]) or "none"
        unplayed = "; ".join(f"'{u['phrase']}' {u['reason']}" for u in report["not_played"])
        op.report({"INFO"}, f"gesturegen: dictionary gestures played: {played}" + (f"; {unplayed}" if unplayed else ""))
    return clip, audio or clip.get("audio")


def _beside_blend(stem, suffix):
    """A new file beside the .blend (or in the temp folder when it is not saved)."""
    folder = bpy.path.abspath("//") if bpy.data.filepath else tempfile.gettempdir()
    return os.path.join(folder, f"{stem}_{int(time.time() * 1000)}{suffix}")


def bonemap_argument(choice):
    """The bone-map argument of gesturegen.retarget for a panel choice: auto, a preset, a file."""
    choice = choice or "AUTO"
    if choice == "AUTO":
        return "auto"
    if choice == "FILE":
        raise ValueError("Bone map is set to a file, but no bone-map file was chosen")
    if choice.lower().endswith(".json"):
        return _file(choice, "Bone-map file")
    return choice


def _warn_about_inheritance(op, armature, rotations):
    """The keys assume each bone inherits its parent's rotation (Blender's default, and what the
    retargeting's FK does); say so when a moved bone's chain does not."""
    bones = armature.data.bones
    odd = sorted({b.name for name in rotations for b in [bones[name]] + list(bones[name].parent_recursive)
                  if not b.use_inherit_rotation})
    if odd:
        op.report({"WARNING"}, "these bones do not inherit rotation, so the pose will differ from the "
                               "clip: " + ", ".join(odd))


def used_bonemap(gesturegen, rig, bonemap):
    """The {joint: bone name} map retarget() used, kept on the Action for export."""
    if bonemap == "auto":
        return gesturegen.detect_bonemap(rig["names"], rig["name"])
    presets = gesturegen.default_bonemap_presets()
    if bonemap in presets:
        return presets[bonemap]
    with open(bonemap, encoding="utf-8") as file:
        return json.load(file)["joints"]


def _control_rig(gesturegen, armature, bonemap):
    """{"controls", "fk_switches", "document"} when the armature is a control rig to key through
    its controls: a generated Rigify rig (auto-detect or the rigify preset) or one whose bone-map
    file names controls it has; else None."""
    if bonemap.lower().endswith(".json"):
        document = gesturegen.read_bonemap(bonemap)
    elif bonemap in ("auto", "rigify") and control_rig.is_generated_rigify(armature):
        document = gesturegen.read_bonemap("rigify")
    else:
        return None
    found = control_rig.find_controls(armature, document)
    if found is not None:
        found["document"] = document
    return found


def _control_solver(gesturegen, context, armature, clip, controls, fps, body_collision):
    """Retargets the deform skeleton (the targets; raises on bad input before anything changes)
    and returns the solver of the controls (control_rig.py)."""
    rig = rig_description.describe(armature, deform_only=True, with_mesh=True)
    joints = {k: v for k, v in controls["document"]["joints"].items() if v is not None}
    targets = gesturegen.retarget_armature_space(clip, rig, joints, fps=fps, body_collision=body_collision)
    controls["used_map"] = targets["bonemap"]
    parents = dict(zip(rig["names"], rig["parents"]))
    return control_rig.ControlSolve(armature, context.view_layer, controls["controls"], joints, parents, targets)


class GESTUREGEN_OT_generate(bpy.types.Operator):
    """Generate gestures for the speech and key them on the active armature"""

    bl_idname = "gesturegen.generate"
    bl_label = "Generate Gestures"
    bl_options = {"REGISTER", "UNDO"}

    audio_path: bpy.props.StringProperty(name="Audio", subtype="FILE_PATH")
    sound_strip: bpy.props.StringProperty(
        name="Sound strip", description="A sound strip of the scene's sequencer to gesture to: its sound is the "
                                        "speech, and the gestures start where its sound starts")
    transcript_path: bpy.props.StringProperty(name="Transcript", subtype="FILE_PATH")
    text: bpy.props.StringProperty(name="Text")
    model_path: bpy.props.StringProperty(name="Model", subtype="FILE_PATH")
    bonemap: bpy.props.StringProperty(name="Bone map", default="AUTO",
                                      description="AUTO, a preset name, or a bone-map .json path")
    clip_path: bpy.props.StringProperty(name="Clip", subtype="FILE_PATH",
                                        description="Apply this .clip.json instead of generating")
    memory_strength: bpy.props.FloatProperty(
        name="Memory strength", default=1.0, min=0.0, max=1.0,
        description="A gesture-memory model: how strongly it follows the gestures it retrieves for the words")
    use_dictionary: bpy.props.BoolProperty(
        name="Use gesture dictionary", default=True,
        description="Play the scene's gesture dictionary where its phrases are spoken")
    body_collision: bpy.props.BoolProperty(
        name="Keep hands out of the body", default=True,
        description="Keep the forearms and hands outside the character's torso (fitted to its skinned mesh)")

    @classmethod
    def poll(cls, context):
        return context.scene is not None

    def execute(self, context):
        wm = context.window_manager
        wm.progress_begin(0, 100)
        try:
            return self._run(context, wm)
        except native.input_error_types() as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        finally:
            wm.progress_end()

    def _run(self, context, wm):
        began = time.perf_counter()
        armature = context.active_object
        if armature is None or armature.type != "ARMATURE":
            raise ValueError("the active object must be an armature (select the character's rig)")
        gesturegen = native.module()
        scene = context.scene
        fps = scene.render.fps / scene.render.fps_base

        clip, audio = _clip_from_inputs(gesturegen, context, self)
        if self.audio_path:
            audio = _file(self.audio_path, "Audio")
        wm.progress_update(20)

        bonemap = bonemap_argument(self.bonemap)
        controls = _control_rig(gesturegen, armature, bonemap)
        start = scene.frame_start
        user_strip = None  # a sound strip the user placed is the speech: keyed from where it plays
        if self.sound_strip and not self.clip_path:
            user_strip = compat.sequencer_strips(scene.sequence_editor)[self.sound_strip]
            _, start = _strip_sound(scene, self.sound_strip)
        detail = ""
        if controls is None:
            rig = rig_description.describe(armature, with_mesh=True)
            rotations = gesturegen.retarget(clip, rig, bonemap, fps=fps, body_collision=self.body_collision)
            used_map = used_bonemap(gesturegen, rig, bonemap)
            _warn_about_inheritance(self, armature, rotations)
            wm.progress_update(40)
            keys = action_writer.replace_action(armature, f"{armature.name} gesture")
        else:
            solver = _control_solver(gesturegen, context, armature, clip, controls, fps,
                                     self.body_collision)  # may refuse: before anything changes
            used_map = controls["used_map"]
            keys = action_writer.replace_action(armature, f"{armature.name} gesture")
            controls["switch_paths"] = control_rig.set_fk_switches(armature, controls["fk_switches"])
            with control_rig.MeshesHidden(rig_description.deformed_meshes(armature, context.view_layer.objects)):
                rotations, worst = solver.solve(lambda i, n: wm.progress_update(20 + int(60 * i / max(n, 1))))
            detail = (f" through its FK controls (IK/FK switched to FK; deform bones within "
                      f"{worst:.2f}° of the solve)")
        count = len(rotations)
        frames = action_writer.write_rotations(
            keys, armature, rotations, start,
            progress=lambda i: wm.progress_update(80 + int(10 * i / max(count, 1))))
        if controls is not None:
            control_rig.key_fk_switches(keys, controls["switch_paths"], start)
        stored_clip.store(keys.action, clip, used_map, start, self.body_collision)

        end = start + max(frames, 1) - 1
        if user_strip is not None:
            end = max(end, user_strip.frame_final_end - 1)
        elif audio:
            strip = speech_strip.place(scene, audio, start, fps, clip.get("audio_offset_s") or 0.0)
            end = max(end, strip.frame_final_end - 1)
        scene.frame_end = end
        scene.frame_set(start)
        wm.progress_update(100)
        seconds = time.perf_counter() - began
        self.report({"INFO"}, f"gesturegen: keyed {count} bones × {frames} frames at {fps:g} fps{detail} "
                              f"(frames {start}–{end}){' with the speech' if audio else ''} "
                              f"in {seconds:.2f} s")
        return {"FINISHED"}
