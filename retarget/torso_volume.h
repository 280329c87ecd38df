#pragma once
// The character's torso as a volume the forearms and hands are kept out of (docs/retargeting.md,
// "Hands out of the body").
//
// Built from the rig's own skinned mesh: the vertices skinned mostly to the TORSO JOINTS — the
// chain from the mapped spine joint up to (not including) the neck, the bone below it (hips /
// pelvis) and side bones hanging from the chain that lead to neither the neck nor an arm (breasts,
// Rigify's pelvis bones) — are cut into horizontal slices along the body's up axis (rest pose,
// body frame of the retargeting): 6 to 24 slices, about 40 vertices each. Each slice is a
// cross-section in the (left, forward) plane around the midpoint of its vertices' 3rd–97th
// percentile ranges: 16 radii, one per 22.5° sector, each the farthest vertex of that sector
// (empty sectors interpolated from their neighbours; one circular [1 2 1]/4 pass that never
// goes below a sector's own farthest vertex), so a flat back, a belly or a rounded-square
// waist are followed, not rounded off to an ellipse. A slice moves rigidly with the torso joint that
// carries most of its vertices. A rig without a mesh gets elliptic slices from its bone lengths:
// a torso 0.84 shoulder widths wide (joint to joint) and 0.56 deep (the default character's fitted
// proportions), from below the spine joint to the neck.
//
// A point's clearance is its signed distance to the slice's outline along the ray from the slice's
// centre through the point (radial: every point of a hand deep inside is pushed out the same way,
// away from the torso's axis), positive outside, in rig units; heights above or below the torso
// have no clearance limit. Everything is in the rig's WORLD frame
// at the pose given by the joints' world transforms.
#include <array>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "retarget/retarget_solver.h"
#include "retarget/skinned_mesh.h"

namespace gesturegen {

struct TorsoSlice {
  static constexpr int kSectors = 16;
  float height = 0;               // body-frame up coordinate of the slice's centre, rest pose
  float centre_left = 0, centre_forward = 0;  // outline centre (body frame, relative to the spine joint)
  // Outline radius towards angle 2πk/16 from the left axis (k = 4: forward), rig units.
  std::array<float, kSectors> radius{};
  int joint = -1;                 // the rig joint the slice moves with

  float radius_towards(float angle) const;  // interpolated between sectors; angle in radians
  float half_width() const { return 0.5f * (radius[0] + radius[kSectors / 2]); }
  float half_depth() const { return 0.5f * (radius[kSectors / 4] + radius[3 * kSectors / 4]); }
};

struct TorsoClearance {
  float distance = std::numeric_limits<float>::infinity();  // signed, rig units; + outside
  Eigen::Vector3f outward = Eigen::Vector3f::Zero();         // world: the distance's gradient (|·| ≥ 1)
};

class TorsoVolume {
 public:
  // From the mesh when it has torso vertices, else from the bones.
  static TorsoVolume fit(const RetargetSolver& solver, const SkinnedMesh* mesh);

  // The joints whose vertices make the torso (see above), rig indices.
  static std::vector<int> torso_joints(const RetargetSolver& solver);

  // The volume at one pose. `world`: every joint's world transform (world_transforms(rig, &local)).
  class Posed {
   public:
    TorsoClearance clearance(const Eigen::Vector3f& point) const;

   private:
    friend class TorsoVolume;
    const TorsoVolume* volume_ = nullptr;
    std::vector<Eigen::Affine3f> to_rest_;  // per slice: posed world → rest world of its joint
  };
  Posed posed(const std::vector<Eigen::Affine3f>& world) const;

  const std::vector<TorsoSlice>& slices() const { return slices_; }
  bool from_mesh() const { return from_mesh_; }
  float slice_spacing() const { return spacing_; }
  float shoulder_width() const { return shoulder_width_; }

 private:
  std::vector<TorsoSlice> slices_;  // bottom to top, evenly spaced by spacing_
  float spacing_ = 0;
  float shoulder_width_ = 0;
  bool from_mesh_ = false;
  Eigen::Matrix3f body_axes_;       // columns left, up, forward (rig world, rest)
  Eigen::Vector3f origin_;          // the spine joint's rest position (rig world)
  std::vector<Eigen::Affine3f> rest_world_;
};

}  // namespace gesturegen
