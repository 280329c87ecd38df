"""The user study's stick-figure overlay (docs/user_study.md), used by render_study.py.

`gesturegen study stickman` draws the condition's clip (the same ted10 direction vectors that were
retargeted onto the character) as one RGBA PNG per video frame, frame k showing the clip at
k / fps; ffmpeg's `overlay` filter puts frame k of that sequence onto frame k of Blender's video,
as an inset in the top-left corner. Both streams start at time 0 at the same rate, so the inset is
frame-synchronous with the character. The audio is copied, the video re-encoded once.
"""
import fractions


def overlay_box(width, height):
    """Where the inset goes: (x, y, w, h) in pixels — the top-left corner (a margin of 2 % of the
    height), 38 % of the frame's height, the overlay window's 2 : 1.6 aspect
    (core/figure/stick_figure_overlay.h), even sizes."""
    box_h = max(8, 2 * int(round(0.38 * height / 2)))
    box_w = max(8, 2 * int(round(box_h * 1.25 / 2)))
    margin = max(2, int(round(0.02 * height)))
    return margin, margin, min(box_w, width - 2 * margin), min(box_h, height - 2 * margin)


def fps_text(fps):
    """A frame rate as ffmpeg takes it: 15 → "15", 29.97 → "30000/1001"."""
    fraction = fractions.Fraction(fps).limit_denominator(1001)
    return str(fraction.numerator) if fraction.denominator == 1 else f"{fraction.numerator}/{fraction.denominator}"


def draw_frames(run, cli, clip, folder, box, fps, frames):
    """The stick-figure sequence folder/frame_00000.png … for `frames` video frames."""
    _, _, box_w, box_h = box
    run([cli, "study", "stickman", "--clip", clip, "--out", folder, "--size", box_w, box_h,
         "--fps", repr(float(fps)), "--frames", frames])
    # ffmpeg reads the pattern's '%' as a format: one in the folder's own name is doubled.
    return str(folder).replace("%", "%%") + "/frame_%05d.png"


def composite(run, movie, sequence, box, fps, out):
    """Blender's movie with the sequence overlaid at the box → out (H.264, the movie's AAC copied)."""
    x, y, _, _ = box
    rate = fps_text(fps)
    run(["ffmpeg", "-v", "error", "-y", "-i", movie, "-framerate", rate, "-start_number", "0", "-i", sequence,
         "-filter_complex", f"[0:v][1:v]overlay=x={x}:y={y}:eof_action=repeat:format=auto,format=yuv420p[v]",
         "-map", "[v]", "-map", "0:a:0", "-c:v", "libx264", "-crf", "18", "-preset", "medium", "-r", rate,
         "-c:a", "copy", "-movflags", "+faststart", out])
