#include "retarget/skinned_mesh.h"

#include <cmath>
#include <string>

#include "core/common/input_error.h"

namespace gesturegen {

int SkinnedMesh::dominant_joint(size_t v) const {
  int best = -1;
  float weight = 0;
  for (int k = 0; k < 4; ++k)
    if (joints[v][k] >= 0 && weights[v][k] > weight) {
      weight = weights[v][k];
      best = joints[v][k];
    }
  return best;
}

std::vector<Eigen::Vector3f> skin_vertices(const SkinnedMesh& mesh, const std::vector<Eigen::Affine3f>& rest_world,
                                           const std::vector<Eigen::Affine3f>& posed_world) {
  std::vector<Eigen::Affine3f> change(rest_world.size());
  for (size_t j = 0; j < rest_world.size(); ++j) change[j] = posed_world[j] * rest_world[j].inverse();
  std::vector<Eigen::Vector3f> out(mesh.vertex_count());
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    float total = 0;
    for (int k = 0; k < 4; ++k) {
      const int j = mesh.joints[v][k];
      if (j < 0 || mesh.weights[v][k] <= 0) continue;
      sum += mesh.weights[v][k] * (change[j] * mesh.rest_positions[v]);
      total += mesh.weights[v][k];
    }
    out[v] = total > 0 ? Eigen::Vector3f(sum / total) : mesh.rest_positions[v];
  }
  return out;
}

void check_skinned_mesh(SkinnedMesh& mesh, const Rig& rig, const std::string& source) {
  const size_t n = mesh.rest_positions.size();
  if (mesh.joints.size() != n || mesh.weights.size() != n)
    throw InputError(source, "mesh", "has " + std::to_string(n) + " positions but " + std::to_string(mesh.joints.size()) +
                                         " joint and " + std::to_string(mesh.weights.size()) + " weight entries");
  const int joint_count = static_cast<int>(rig.joints.size());
  for (size_t v = 0; v < n; ++v) {
    if (!mesh.rest_positions[v].allFinite())
      throw InputError(source, "mesh.positions[" + std::to_string(v) + "]", "is not finite");
    float total = 0;
    for (int k = 0; k < 4; ++k) {
      const int j = mesh.joints[v][k];
      if (j < -1 || j >= joint_count)
        throw InputError(source, "mesh.joints[" + std::to_string(v) + "]",
                         "names joint " + std::to_string(j) + ", outside the rig's " + std::to_string(joint_count));
      const float w = mesh.weights[v][k];
      if (!std::isfinite(w) || w < 0)
        throw InputError(source, "mesh.weights[" + std::to_string(v) + "]", "is negative or not finite");
      if (j >= 0) total += w;
    }
    if (total > 0) {
      for (int k = 0; k < 4; ++k) mesh.weights[v][k] = mesh.joints[v][k] >= 0 ? mesh.weights[v][k] / total : 0.0f;
    } else {
      mesh.joints[v] = {-1, -1, -1, -1};
      mesh.weights[v] = Eigen::Vector4f::Zero();
    }
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int corner : mesh.triangles[t])
      if (corner < 0 || static_cast<size_t>(corner) >= n)
        throw InputError(source, "mesh.triangles[" + std::to_string(t) + "]",
                         "names vertex " + std::to_string(corner) + " of " + std::to_string(n));
}

}  // namespace gesturegen
