#pragma once
// The two rotation facts every step of retarget/ shares, written once so that they agree:
// the value of π and the sign rule that keeps a joint's quaternions in one hemisphere.
#include <Eigen/Geometry>

namespace gesturegen {

// float code uses static_cast<float>(kPi): the float nearest π, as its own literals were.
constexpr double kPi = 3.14159265358979323846;

// q and −q are the same rotation, but interpolation between frames (slerp here, linear in
// Blender and glTF viewers) turns the long way round when neighbours differ in sign. Returns
// whichever of q and −q lies in `reference`'s hemisphere (q·reference ≥ 0): the joint's
// previous frame, or its rest rotation on the first.
inline Eigen::Quaternionf in_hemisphere_of(const Eigen::Quaternionf& q, const Eigen::Quaternionf& reference) {
  Eigen::Quaternionf kept = q;
  if (q.dot(reference) < 0) kept.coeffs() = -q.coeffs();
  return kept;
}

}  // namespace gesturegen
