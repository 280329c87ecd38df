#pragma once
// The "ted10" upper-body skeleton of the TED Gesture dataset (Yoon et al. 2020), DESIGN §4.
// A pose is 9 unit direction vectors, child joint − parent joint, in bone order below.
#include <array>
#include <string_view>

#include <Eigen/Core>

namespace gesturegen::ted10 {

constexpr int kJointCount = 10;
constexpr int kBoneCount = 9;
constexpr int kPoseDims = kBoneCount * 3;  // 27 floats per frame

// Joint indices. "Left" is the character's own left.
enum Joint : int {
  kSpine = 0, kNeck = 1, kNose = 2, kHead = 3,
  kLeftShoulder = 4, kLeftElbow = 5, kLeftWrist = 6,
  kRightShoulder = 7, kRightElbow = 8, kRightWrist = 9,
};

// Bone indices of the arms (bones() below: shoulder→elbow is the upper arm, elbow→wrist the
// forearm). Bones 3 and 6 are the clavicles, neck→shoulder.
constexpr int kLeftUpperArm = 4, kLeftForearm = 5, kRightUpperArm = 7, kRightForearm = 8;
constexpr int kArmBones[4] = {kLeftUpperArm, kLeftForearm, kRightUpperArm, kRightForearm};

struct Bone {
  int parent;
  int child;
  float mean_length;  // in the dataset's units (spine→neck ≈ 0.26)
};

// Bone b points from joint bones()[b].parent to joint bones()[b].child; parents come first.
const std::array<Bone, kBoneCount>& bones();

// Joint names as the bone-map format spells them: "spine", "neck", "nose", "head",
// "l_shoulder", "l_elbow", "l_wrist", "r_shoulder", "r_elbow", "r_wrist".
const std::array<std::string_view, kJointCount>& joint_names();

// The dataset-wide mean direction vectors, in the dataset frame (up is −y). The model sees
// dir_vec − mean_dir_vec and adds it back on output.
const std::array<Eigen::Vector3f, kBoneCount>& mean_dir_vec();

// Returns the joint index for a bone-map joint name, or −1.
int joint_index(std::string_view name);

}  // namespace gesturegen::ted10
