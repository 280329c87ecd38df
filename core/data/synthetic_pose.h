#pragma once
// Poses of the synthetic corpus, built from joint angles rather than from vectors so every pose
// is one a body can take. All vectors are in the dataset frame (up −y, facing +z, the
// character's left −x); angles are in degrees.
//
// Arm (per side, in the torso's frame):
//   upper arm u = cos(elevation)·down + sin(elevation)·(cos(azimuth)·forward + sin(azimuth)·outward)
//     elevation 0 = hanging, 90 = horizontal; azimuth 0 = forward, +90 = out to the side,
//     negative = across the body.
//   forearm   f = cos(elbow)·u + sin(elbow)·s, where s is the direction the upper arm would rise
//     in (∂u/∂elevation) turned by `swivel` about u towards the body's midline. elbow is the
//     flexion: 0 straight, never negative (no hyperextension).
// Torso: the spine leans forward / sideways; shoulders and arms ride on it. Head: pitch (nod,
// positive = chin down) and yaw (positive = towards the character's left) applied to the ted10
// mean head vectors.
#include <Eigen/Core>

#include "core/skeleton/direction_vectors.h"

namespace gesturegen {

struct ArmAngles {
  double elevation = 8;  // [0, 120]
  double azimuth = 15;   // [−35, 100]
  double elbow = 25;     // [0, 145]
  double swivel = 10;    // [−30, 60]
};

enum class Side { Left, Right };

struct SyntheticPose {
  ArmAngles left, right;
  double lean_forward = 2, lean_side = 0;  // torso, degrees (lean_side > 0 towards the left)
  double head_pitch = 0, head_yaw = 0;     // degrees
  double shrug = 0;                        // 0..1, shoulders raised
};

// The anatomical limits above, applied by clamping.
ArmAngles clamp_to_range(const ArmAngles& arm);

// True when, with ted10 mean bone lengths and an upright torso, neither the elbow nor any point
// of the forearm or upper arm lies inside the torso box, and the wrist is not behind the back
// (wrist z ≥ −0.05; the back is at z ≈ −0.12).
bool arm_is_plausible(const ArmAngles& arm, Side side);

// clamp_to_range, then blends towards `fallback` (which must itself be plausible) just far
// enough for arm_is_plausible to hold.
ArmAngles make_plausible(const ArmAngles& arm, Side side, const ArmAngles& fallback);

// Joint positions (spine at the origin, mean bone lengths) and the 27-float pose.
JointPositions synthetic_joint_positions(const SyntheticPose& pose);
Eigen::Matrix<float, 1, ted10::kPoseDims> synthetic_dir_vecs(const SyntheticPose& pose);

}  // namespace gesturegen
