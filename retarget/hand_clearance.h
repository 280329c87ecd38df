#pragma once
// Keeps the forearms and hands out of the torso (docs/retargeting.md, "Hands out of the body").
//
// Direction-exact retargeting puts a ted10-sized arm on the character's own, usually wider, body,
// so a hand the clip holds in front of the belly can end up inside it. After the solve, per frame
// and per arm, points on the forearm and hand are kept outside the TorsoVolume:
//   points   with a mesh, up to 192 vertices skinned to the forearm, the hand and the fingers
//            (spread by farthest-point sampling) — the limb's own surface; without one, points on
//            the elbow→wrist→hand-end axis with a radius of 0.09 shoulder widths;
//   target   each point's clearance c (rig units: its distance outside the torso's outline, less
//            0.02 shoulder widths of skin — the mesh between the outline's vertices can bulge
//            that far) becomes c + ramp(c): ramp = 0 beyond the margin m (0.05 shoulder widths),
//            −c deep inside, and the smooth (m − c)² / 4m in between, so the push fades in with
//            continuous slope — no kink and no jump when a hand starts to touch the body;
//   change   the smallest turn of the upper arm about the shoulder and of the forearm about the
//            elbow, each perpendicular to its own bone (no twist): x minimising
//            λ|x|² + Σ max(0, target − clearance(x))² (√λ = 0.01 shoulder widths per radian) by
//            Gauss–Newton, 30 iterations at most, started from the previous frame's correction so
//            that consecutive frames stay on one branch (hand pushed forward, or sideways).
// Frames where every point is beyond the margin are left exactly as solved.
#include <Eigen/Core>

#include "retarget/retarget_solver.h"
#include "retarget/skinned_mesh.h"
#include "retarget/torso_volume.h"

namespace gesturegen {

struct HandClearanceReport {
  Eigen::Index frames = 0;
  Eigen::Index frames_adjusted = 0;   // frames where an arm was turned
  float largest_turn_deg = 0;         // the largest turn of an upper arm or forearm, degrees
};

class HandClearance {
 public:
  // `mesh` may be null (or have no vertices on the arms): then the bone-length points are used.
  HandClearance(const RetargetSolver& solver, const SkinnedMesh* mesh);

  // Adjusts the shoulder and elbow rotations of `animation` (which came from `solver`) in place.
  HandClearanceReport apply(JointAnimation& animation) const;

  const TorsoVolume& torso() const { return torso_; }

  struct ArmPoint {
    Eigen::Vector3f rest;  // rig world, rest pose
    int joint;             // the joint it moves with
    float radius;          // 0 for mesh vertices (they are the surface)
  };
  const std::vector<ArmPoint>& arm_points(int side) const { return points_[side]; }

 private:
  // An arm's correction on one frame: world rotation vectors (radians) of the upper arm about the
  // shoulder and of the forearm about the elbow; the next frame starts from it.
  struct ArmCorrection {
    Eigen::Vector3f upper = Eigen::Vector3f::Zero(), fore = Eigen::Vector3f::Zero();
    bool active = false;  // the arm was being kept out on the last frame
  };
  // Returns the largest turn (radians) made on this frame's arm, 0 when nothing changed.
  float clear_arm(int side, const TorsoVolume::Posed& torso, std::vector<Eigen::Quaternionf>& local,
                  ArmCorrection& previous) const;

  const RetargetSolver& solver_;
  TorsoVolume torso_;
  std::vector<Eigen::Affine3f> rest_world_;
  std::array<std::vector<ArmPoint>, 2> points_;
  float margin_ = 0;
  float skin_ = 0;
};

}  // namespace gesturegen
