#pragma once
// Direction vectors → joint rotations on a rig (DESIGN §8, docs/retargeting.md).
//
// The clip's vectors are first re-expressed in the rig's BODY FRAME, read from the rest pose:
// up = spine→neck, left = r_shoulder→l_shoulder (made orthogonal to up), forward = left × up.
// The clip's own body frame is fixed by its coordinate frame (dataset: up −y, left −x, forward
// +z). So a rig facing any direction, in T-pose or A-pose, at any scale, gets the same motion.
//
// Per frame, starting from the rest pose, in this order (each step sees the result of the last):
//   spine      the mapped spine joint turns so the world vector spine→neck points exactly along
//              the clip's, and the shoulder line turns about it as the clip's
//              (l_shoulder − r_shoulder) does;
//   head       the "head carrier" (the mapped neck bone when the shoulders do not hang from it,
//              else the mapped head bone) gets the clip's head rotation relative to the ted10
//              mean pose — the rotation taking the mean (neck→nose, nose→head) frame to the
//              frame's — applied in world space on top of its rest orientation;
//   clavicles  the clavicle bone (the top of the chain between the chest and the upper arm that
//              does not carry the neck) turns so its vector to the shoulder joint makes the clip's
//              neck→shoulder swing relative to the mean pose; its twist follows the chest;
//   upper arms the mapped shoulder joint turns so shoulder→elbow points exactly along the clip's,
//              twisted so the elbow's natural hinge (the rest bend, or for a straight rest arm the
//              axis that bends the forearm forward) is perpendicular to the clip's arm plane;
//   forearms   the mapped elbow joint turns so elbow→wrist points exactly along the clip's.
// Unmapped bones (twist bones, extra spine bones, fingers, legs) keep their rest rotation; the
// vectors between mapped joints are measured through them. Quaternions of each joint stay in
// one hemisphere from frame to frame (q and −q are the same rotation; interpolators are not).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/skeleton/bone_map.h"
#include "core/skeleton/coordinate_frame.h"
#include "core/skeleton/framed_poses.h"
#include "core/skeleton/rig.h"

namespace gesturegen {

// Local rotations (relative to the parent, the rig's own convention) of the joints the
// retargeting moves, for every frame.
struct JointAnimation {
  std::vector<int> joints;                                   // rig joint indices, parents first
  std::vector<std::vector<Eigen::Quaternionf>> rotations;    // [frame][k] for joints[k]
  double fps = 15.0;
  Eigen::Index frame_count() const { return static_cast<Eigen::Index>(rotations.size()); }
  // Every joint's local rotation at one frame (rest rotation for joints not animated).
  std::vector<Eigen::Quaternionf> full_pose(const Rig& rig, Eigen::Index frame) const;
};

class RetargetSolver {
 public:
  // Validates the rig and map once. Throws InputError(rig_source, "bone map", …) listing every
  // ted10 joint the rig cannot hold: a required joint not mapped or not in the rig, a neck not
  // above the spine, an elbow not below its shoulder, a wrist not below its elbow, joints that
  // sit on top of each other in the rest pose.
  RetargetSolver(const Rig& rig, const BoneMap& map, const std::string& rig_source);

  // Local rotations per frame, at the poses' rate.
  JointAnimation solve(const FramedPoses& poses) const;

  // One frame: the local rotation of every rig joint.
  std::vector<Eigen::Quaternionf> solve_frame(const FramedPoses& poses, Eigen::Index frame) const;

  // The rig's rest body frame: columns left, up, forward (unit) in the rig's world frame.
  const Eigen::Matrix3f& body_axes() const { return rig_body_axes_; }
  const Rig& rig() const { return rig_; }

  // Rotation taking vectors of `clip_frame` into the rig's world (model) frame, body to body.
  Eigen::Matrix3f clip_to_rig(CoordinateFrame clip_frame) const;

  // The rig joint index of a ted10 joint, or −1 (nose/head unmapped).
  int joint_of(int ted10_joint) const { return mapped_[ted10_joint]; }
  int head_carrier() const { return head_carrier_; }
  int clavicle(int side) const { return clavicle_[side]; }  // side 0 = left, 1 = right; −1 none
  // The elbow hinge of each arm in the upper-arm joint's local frame (unit).
  const Eigen::Vector3f& hinge_local(int side) const { return hinge_local_[side]; }
  const std::vector<int>& animated_joints() const { return animated_; }

 private:
  const Rig& rig_;
  std::array<int, ted10::kJointCount> mapped_{};
  int head_carrier_ = -1;
  std::array<int, 2> clavicle_{-1, -1};
  std::array<Eigen::Vector3f, 2> hinge_local_;
  Eigen::Matrix3f rig_body_axes_;  // columns: left, up, forward in the rig's world frame
  std::vector<Eigen::Quaternionf> rest_world_rotation_;
  std::vector<Eigen::Vector3f> rest_world_position_;
  std::vector<int> animated_;
};

}  // namespace gesturegen
