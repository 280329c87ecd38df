#pragma once
// One ted10 pose drawn as a stick figure: the drawing shared by the figure strips
// (stick_figure_strip.h) and the user study's per-frame overlay (stick_figure_overlay.h), so both
// show a pose the same way.
//
// Colours: torso and head dark grey, the character's left arm blue, its right arm red. Each group
// is drawn into its own coverage mask (strokes max-merged, so a translucent figure does not darken
// where its own bones meet) and the masks are then composited in that order.
#include <functional>
#include <vector>

#include "core/image/rgba_image.h"
#include "core/image/shapes.h"
#include "core/skeleton/direction_vectors.h"

namespace gesturegen::figure {

// The window a pose is drawn in, in ted10 bone-length units, spine joint at the origin, glTF frame
// (+x the character's left, +y up): x ∈ [−kPoseWindowHalfWidth, kPoseWindowHalfWidth],
// y ∈ [−kPoseWindowBelow, kPoseWindowAbove]. Arms stretched sideways (≈ 1.0) and the head
// (≈ 0.58 above the spine) fit with a margin.
constexpr float kPoseWindowHalfWidth = 1.1f;
constexpr float kPoseWindowAbove = 1.25f;
constexpr float kPoseWindowBelow = 0.75f;

// Where a glTF-frame (x, y) of a pose lands in pixels.
using PoseProjection = std::function<image::Point(float x_gltf, float y_gltf)>;

// Three masks of the given size, one per colour group.
std::vector<image::CoverageMask> pose_masks(int width, int height);

// Draws the bones of one pose (joints from joint_positions in the glTF frame) into the masks:
// round-capped lines `line_width` pixels wide, a disc on every joint.
void draw_pose(std::vector<image::CoverageMask>& masks, const JointPositions& joints,
               const PoseProjection& project, float line_width);

// Composites the masks onto the image in the group colours at `alpha`, then clears them.
void composite_pose(image::RgbaImage& image, std::vector<image::CoverageMask>& masks, float alpha);

}  // namespace gesturegen::figure
