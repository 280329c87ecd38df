#include "core/skeleton/ted10.h"

namespace gesturegen::ted10 {

const std::array<Bone, kBoneCount>& bones() {
  static const std::array<Bone, kBoneCount> table{{
      {kSpine, kNeck, 0.26f}, {kNeck, kNose, 0.18f}, {kNose, kHead, 0.14f},
      {kNeck, kLeftShoulder, 0.22f}, {kLeftShoulder, kLeftElbow, 0.36f},
      {kLeftElbow, kLeftWrist, 0.33f}, {kNeck, kRightShoulder, 0.22f},
      {kRightShoulder, kRightElbow, 0.36f}, {kRightElbow, kRightWrist, 0.33f},
  }};
  return table;
}

const std::array<std::string_view, kJointCount>& joint_names() {
  static const std::array<std::string_view, kJointCount> names{
      "spine", "neck", "nose", "head", "l_shoulder", "l_elbow", "l_wrist",
      "r_shoulder", "r_elbow", "r_wrist"};
  return names;
}

const std::array<Eigen::Vector3f, kBoneCount>& mean_dir_vec() {
  static const std::array<Eigen::Vector3f, kBoneCount> mean{{
      {0.0154009f, -0.9690125f, -0.0884354f}, {-0.0022264f, -0.8655276f, 0.4342174f},
      {-0.0035145f, -0.8755367f, -0.4121039f}, {-0.9236511f, 0.3061306f, -0.0012415f},
      {-0.5155854f, 0.8129665f, 0.0871897f}, {0.2348464f, 0.1846561f, 0.8091402f},
      {0.9271948f, 0.2960011f, -0.013189f}, {0.5233978f, 0.8092403f, 0.0725451f},
      {-0.2037076f, 0.1924306f, 0.8196916f},
  }};
  return mean;
}

int joint_index(std::string_view name) {
  const auto& names = joint_names();
  for (int j = 0; j < kJointCount; ++j)
    if (names[j] == name) return j;
  return -1;
}

}  // namespace gesturegen::ted10
