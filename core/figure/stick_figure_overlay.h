#pragma once
// The user study's stick-figure overlay (docs/user_study.md): one small RGBA image per video
// frame showing the clip's pose at that frame's time, which scripts/render_study.py composites
// into a corner of the rendered character video. Drawn from the clip itself (not from the
// retargeted character), so raters can compare the character with the motion it was given.
//
// Frame k of a video at `video_fps` shows the clip at time k / video_fps: between two clip frames
// the bone directions are interpolated linearly and re-normalised (the retargeted animation is
// resampled with slerp over the same span), before the first frame and after the last the pose is
// held, as Blender holds the animation's end keys.
//
// Image: a translucent white panel (alpha `background_alpha`) filling the whole image, the pose
// opaque on it, front view as in the strips (the character's left arm, blue, on the image's
// right). An inset is small, so its window is tighter than the strips' (stick_pose.h): what the
// ted10 mean bone lengths can reach, with a little margin — hands straight out sideways reach
// |x| ≈ 0.89, raised 0.88 above the spine, hanging 0.5 below it, the head top ≈ 0.58:
//   x ∈ [−kOverlayHalfWidth, kOverlayHalfWidth], y ∈ [−kOverlayBelow, kOverlayAbove],
// scaled to fit and centred:
//   u = min(width / (2·kOverlayHalfWidth), height / (kOverlayAbove + kOverlayBelow)),
//   a glTF-frame point (x, y) is drawn at (width/2 + x·u, height/2 + (c − y)·u),
//   c = (kOverlayAbove − kOverlayBelow) / 2 = 0.2, the window's vertical centre.
// Linear light, premultiplied alpha (rgba_image.h).
#include "core/image/rgba_image.h"
#include "core/image/shapes.h"
#include "core/skeleton/pose_sequence.h"

namespace gesturegen::figure {

constexpr float kOverlayHalfWidth = 1.0f;
constexpr float kOverlayAbove = 1.0f;
constexpr float kOverlayBelow = 0.6f;

// The pose (one row) of `poses`, sampled at `clip_fps`, at time `seconds`, as described above.
PoseSequence pose_at_time(const PoseSequence& poses, double clip_fps, double seconds);

struct OverlayStyle {
  int width = 125, height = 100;  // pixels (the window's 2 : 1.6 fits exactly)
  float background_alpha = 0.6f;
};

// Pixels per bone-length unit and the projection of the formula above.
float overlay_pixels_per_unit(const OverlayStyle& style);
image::Point overlay_project(const OverlayStyle& style, float x_gltf, float y_gltf);

// Draws one pose (the first row of `pose`, glTF frame) as an overlay image.
image::RgbaImage draw_overlay_frame(const PoseSequence& pose, const OverlayStyle& style);

}  // namespace gesturegen::figure
