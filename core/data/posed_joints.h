#pragma once
// The ted10 joints of a posed skeleton of any kind, frame by frame → a ted10 motion in the dataset
// frame (up −y, facing +z, the character's left −x). BVH import (bvh_import.h) gives it the joints
// its forward kinematics places; the Blender add-on gives it the heads of an armature's posed
// bones, so a user's hand-keyed Action becomes a gesture-dictionary entry through the same rules.
//
// Body frame, one rotation for the whole motion (turns of the body stay in the motion): up =
// spine→neck averaged over all frames, snapped to the nearest axis of the skeleton's own space when
// within 35° of it (its Y-up or Z-up; a leaning speaker keeps the lean); facing = (shoulder line
// r→l) × up, averaged and made perpendicular to up. Right-handed axes are assumed. Lengths never
// matter: direction vectors are scale-free.
// Head: with nose and head both given, their positions; else the head's up direction (neck → the
// head's top) and the body's facing give the two head vectors in the ted10 mean pose's
// proportions: nods move them, head yaw does not.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/skeleton/pose_sequence.h"

namespace gesturegen {

// The rotation from the skeleton's axes to the dataset frame, and the up and facing it came from.
struct BodyFrame {
  Eigen::Matrix3d file_to_dataset;
  Eigen::Vector3d up_in_file;
  Eigen::Vector3d facing_in_file;
};

struct PosedJoints {
  // Per frame, the ted10 joints in ted10 order (nose and head ignored unless head_mapped).
  std::vector<std::array<Eigen::Vector3d, ted10::kJointCount>> joints;
  // Per frame, the head's top (used when !head_mapped): a head bone's tip, or the head joint.
  std::vector<Eigen::Vector3d> head_tops;
  bool head_mapped = false;
};

struct PosedMotion {
  PoseSequence dir_vecs;  // frames × 27, dataset frame
  BodyFrame body_frame;
};

// `source` names the skeleton in errors. InputError for no frames, a spine on the neck in every
// frame, a shoulder line that never crosses the up direction, a head top on the neck, and any
// joint that coincides with its parent (direction_vectors).
PosedMotion posed_joints_to_dir_vecs(const PosedJoints& posed, const std::string& source);

}  // namespace gesturegen
