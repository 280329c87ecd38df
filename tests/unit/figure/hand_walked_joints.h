#pragma once
// Joint positions walked by hand from DESIGN §4's bone table (parents and lengths written out
// here), not through the library's joint_positions(): the figure tests check drawings against it.
#include <array>

#include <Eigen/Core>

#include "core/skeleton/pose_sequence.h"

namespace gesturegen::figure {

inline std::array<Eigen::Vector3f, 10> walk_bones(const PoseSequence& poses, int frame) {
  const int parent[9] = {0, 1, 2, 1, 4, 5, 1, 7, 8};
  const float length[9] = {0.26f, 0.18f, 0.14f, 0.22f, 0.36f, 0.33f, 0.22f, 0.36f, 0.33f};
  std::array<Eigen::Vector3f, 10> joints;
  joints[0] = Eigen::Vector3f::Zero();
  for (int b = 0; b < 9; ++b) joints[b + 1] = joints[parent[b]] + length[b] * bone_vector(poses, frame, b).normalized();
  return joints;
}

}  // namespace gesturegen::figure
