#pragma once
// How often a hand or a forearm is inside the torso, measured on the character's own skinned mesh
// — not on the TorsoVolume the collision rule keeps them out of, so the rule is checked by
// something it does not share. Per frame the mesh is skinned (linear blend, every influence); a
// point (per arm up to 64 vertices skinned to the wrist joint and below — the hand — and 64
// skinned to the elbow joint and between — the forearm — spread by farthest-point sampling) is
// inside the torso when the generalized winding number around it of the torso's triangles (those
// with a corner skinned mostly to a torso joint, TorsoVolume::torso_joints) exceeds 0.5 in
// magnitude (van Oosterom–Strackee solid angles; the surface is open at the neck, arms and legs,
// which the winding number tolerates).
//
// Also the arm's jitter, the RMS over frames of the wrist's second difference (rig units per
// frame²), to check the collision rule adds none.
#include <Eigen/Core>

#include "retarget/retarget_solver.h"
#include "retarget/skinned_mesh.h"

namespace gesturegen {

struct HandTorsoContact {
  Eigen::Index frames = 0;
  Eigen::Index frames_with_hand_inside = 0;     // a hand point inside the torso
  Eigen::Index frames_with_forearm_inside = 0;  // a forearm point inside the torso
  double share() const { return frames ? static_cast<double>(frames_with_hand_inside) / static_cast<double>(frames) : 0; }
  double forearm_share() const {
    return frames ? static_cast<double>(frames_with_forearm_inside) / static_cast<double>(frames) : 0;
  }
};

// `mesh` must have triangles and hand vertices; an empty result (frames = 0) otherwise.
HandTorsoContact measure_hand_torso_contact(const RetargetSolver& solver, const SkinnedMesh& mesh,
                                            const JointAnimation& animation);

// RMS of the second difference of both wrists' world positions over the animation's frames.
double wrist_jitter(const RetargetSolver& solver, const JointAnimation& animation);

// The largest angle (degrees) between the world directions shoulder→elbow and elbow→wrist of two
// animations of the same rig, over frames where `only` is null or only[f] is true.
double largest_arm_direction_change_deg(const RetargetSolver& solver, const JointAnimation& a, const JointAnimation& b,
                                        const std::vector<bool>* only = nullptr);

}  // namespace gesturegen
