#pragma once
// A rig's skinned mesh in its rest (bind) pose: vertex positions in the rig's WORLD frame (the
// frame world_transforms() of core/skeleton/rig.h uses, rig units), up to four joint influences
// per vertex and the triangles. The torso volume is fitted to it (retarget/torso_volume.h) and
// the hand-in-torso measure skins it (retarget/hand_torso_contact.h). Filled from a glTF skin
// (retarget/gltf_skinned_mesh.h) or from what the Blender add-on reads off an armature's meshes.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/skeleton/rig.h"

namespace gesturegen {

struct SkinnedMesh {
  std::vector<Eigen::Vector3f> rest_positions;  // rig world, rest pose
  std::vector<std::array<int, 4>> joints;       // rig joint indices per vertex, −1 = unused slot
  std::vector<Eigen::Vector4f> weights;         // per vertex, summing to 1
  std::vector<std::array<int, 3>> triangles;    // vertex indices

  bool empty() const { return rest_positions.empty(); }
  size_t vertex_count() const { return rest_positions.size(); }
  // The joint with the largest weight on vertex v (−1 when it has none).
  int dominant_joint(size_t v) const;
};

// Linear blend skinning: every vertex at the pose whose joint world transforms are `posed_world`
// (rest_world: the rig's rest world transforms, world_transforms(rig)).
std::vector<Eigen::Vector3f> skin_vertices(const SkinnedMesh& mesh, const std::vector<Eigen::Affine3f>& rest_world,
                                           const std::vector<Eigen::Affine3f>& posed_world);

// Throws InputError(source, field, …) for arrays of different lengths, a joint index outside the
// rig, a non-finite number or a triangle naming a vertex that does not exist; normalises weights
// (a vertex without weight gets joint −1).
void check_skinned_mesh(SkinnedMesh& mesh, const Rig& rig, const std::string& source);

}  // namespace gesturegen
