#include "core/skeleton/direction_vectors.h"

#include <string>

#include "core/common/input_error.h"

namespace gesturegen {

JointPositions joint_positions(const PoseSequence& poses, Eigen::Index frame, float scale,
                               const Eigen::Vector3f& root) {
  JointPositions joints;
  joints[ted10::kSpine] = root;
  const auto& bones = ted10::bones();
  for (int b = 0; b < ted10::kBoneCount; ++b) {
    Eigen::Vector3f direction = bone_vector(poses, frame, b);
    const float norm = direction.norm();
    if (norm > 0.0f) direction /= norm;
    joints[bones[b].child] = joints[bones[b].parent] + scale * bones[b].mean_length * direction;
  }
  return joints;
}

Eigen::Matrix<float, 1, ted10::kPoseDims> direction_vectors(const JointPositions& joints,
                                                            const char* source) {
  Eigen::Matrix<float, 1, ted10::kPoseDims> row;
  const auto& bones = ted10::bones();
  for (int b = 0; b < ted10::kBoneCount; ++b) {
    const Eigen::Vector3f offset = joints[bones[b].child] - joints[bones[b].parent];
    const float norm = offset.norm();
    if (!(norm > 1e-8f))
      throw InputError(source, "joint " + std::string(ted10::joint_names()[bones[b].child]),
                       "sits on its parent " + std::string(ted10::joint_names()[bones[b].parent]) +
                           ", so the bone has no direction");
    row.segment<3>(3 * b) = offset / norm;
  }
  return row;
}

void normalise_bone_vectors(PoseSequence& poses) {
  for (Eigen::Index f = 0; f < poses.rows(); ++f)
    for (int b = 0; b < ted10::kBoneCount; ++b) {
      auto v = bone_vector(poses, f, b);
      const float norm = v.norm();
      if (norm > 0.0f) v /= norm;
    }
}

}  // namespace gesturegen
