"""The speech as a sound strip in the scene's sequencer, placed so the audio time `offset_s`
plays at `start_frame` (a clip's frame 0 is at that audio time). One strip per scene: a previous
gesturegen strip is replaced."""
import os

try:
    from . import compat
except ImportError:  # imported on its own, from the add-on's folder, by scripts/render_study.py
    import compat

STRIP_NAME = "gesturegen speech"


def place(scene, audio_path, start_frame, fps, offset_s=0.0):
    editor = scene.sequence_editor or scene.sequence_editor_create()
    strips = compat.sequencer_strips(editor)
    for strip in list(strips):
        if strip.get("gesturegen"):
            strips.remove(strip)
    channel = 1
    used = {s.channel for s in strips}
    while channel in used:
        channel += 1
    strip = strips.new_sound(STRIP_NAME, os.path.abspath(audio_path), channel,
                                       int(round(start_frame - offset_s * fps)))
    strip["gesturegen"] = True
    return strip
