#include "core/figure/stick_figure_overlay.h"

#include <algorithm>
#include <cmath>

#include "core/figure/stick_pose.h"
#include "core/skeleton/direction_vectors.h"

namespace gesturegen::figure {

PoseSequence pose_at_time(const PoseSequence& poses, double clip_fps, double seconds) {
  const Eigen::Index last = poses.rows() - 1;
  const double position = std::clamp(seconds * clip_fps, 0.0, static_cast<double>(last));
  const Eigen::Index before = std::min<Eigen::Index>(static_cast<Eigen::Index>(std::floor(position)), last);
  const Eigen::Index after = std::min<Eigen::Index>(before + 1, last);
  const float weight = static_cast<float>(position - static_cast<double>(before));
  PoseSequence pose = (1.0f - weight) * poses.row(before) + weight * poses.row(after);
  normalise_bone_vectors(pose);  // an interpolated direction, not a shortened vector
  return pose;
}

float overlay_pixels_per_unit(const OverlayStyle& style) {
  return std::min(style.width / (2.0f * kOverlayHalfWidth), style.height / (kOverlayAbove + kOverlayBelow));
}

image::Point overlay_project(const OverlayStyle& style, float x_gltf, float y_gltf) {
  const float unit = overlay_pixels_per_unit(style);
  const float centre = (kOverlayAbove - kOverlayBelow) / 2.0f;
  return {style.width / 2.0f + x_gltf * unit, style.height / 2.0f + (centre - y_gltf) * unit};
}

image::RgbaImage draw_overlay_frame(const PoseSequence& pose, const OverlayStyle& style) {
  image::RgbaImage overlay(style.width, style.height);
  image::CoverageMask panel(style.width, style.height);
  image::fill_rect(panel, 0.0f, 0.0f, static_cast<float>(style.width), static_cast<float>(style.height));
  image::composite(overlay, panel, image::srgb8(255, 255, 255, style.background_alpha));
  // Thick enough to read at the small sizes an inset has (≥ 1.5 px).
  const float line_width = std::max(1.5f, 0.05f * overlay_pixels_per_unit(style));
  std::vector<image::CoverageMask> masks = pose_masks(style.width, style.height);
  draw_pose(masks, joint_positions(pose, 0),
            [&](float x, float y) { return overlay_project(style, x, y); }, line_width);
  composite_pose(overlay, masks, 1.0f);
  return overlay;
}

}  // namespace gesturegen::figure
