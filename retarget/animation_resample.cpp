#include "retarget/animation_resample.h"

#include <cmath>

#include "retarget/rotation_math.h"

namespace gesturegen {

JointAnimation resample_animation(const JointAnimation& animation, double fps) {
  if (fps == animation.fps || animation.rotations.empty()) {
    JointAnimation copy = animation;
    copy.fps = fps;
    return copy;
  }
  JointAnimation out;
  out.joints = animation.joints;
  out.fps = fps;
  const Eigen::Index n = animation.frame_count();
  const double span_s = static_cast<double>(n - 1) / animation.fps;
  // The small epsilon keeps a last frame that lands on the span's end despite rounding.
  const auto count = static_cast<Eigen::Index>(std::floor(span_s * fps + 1e-6)) + 1;
  for (Eigen::Index k = 0; k < count; ++k) {
    const double source = std::min(static_cast<double>(k) / fps * animation.fps, static_cast<double>(n - 1));
    const auto i = static_cast<Eigen::Index>(std::floor(source));
    const Eigen::Index next = std::min(i + 1, n - 1);
    const float t = static_cast<float>(source - static_cast<double>(i));
    std::vector<Eigen::Quaternionf> row;
    for (size_t j = 0; j < animation.joints.size(); ++j) {
      const Eigen::Quaternionf q = animation.rotations[i][j].slerp(t, animation.rotations[next][j]).normalized();
      row.push_back(out.rotations.empty() ? q : in_hemisphere_of(q, out.rotations.back()[j]));
    }
    out.rotations.push_back(std::move(row));
  }
  return out;
}

}  // namespace gesturegen
