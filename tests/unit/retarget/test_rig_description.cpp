// Rigs from Blender-style descriptions (head/tail/roll in armature space).
#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "retarget/retarget_solver.h"
#include "retarget/rig_description.h"
#include "synthetic_rigs.h"

namespace gesturegen {
namespace {

using Eigen::Vector3f;

TEST(RigDescription, BoneYAxisRunsHeadToTailAndRollTurnsAboutIt) {
  // Known answers (checked against Blender 3.4's Bone.matrix_local): a bone along +X without
  // roll is +Y turned −90° about Z, so its columns are X' = (0, −1, 0), Y' = (1, 0, 0), Z' = Z.
  const Eigen::Matrix3f along_x = blender_bone_rotation({2, 0, 0}, 0);
  EXPECT_TRUE(along_x.col(1).isApprox(Vector3f(1, 0, 0), 1e-6f));
  EXPECT_TRUE(along_x.col(0).isApprox(Vector3f(0, -1, 0), 1e-6f));
  EXPECT_TRUE(along_x.col(2).isApprox(Vector3f(0, 0, 1), 1e-6f));
  // Along +Z: X stays X, Z' = −Y.
  const Eigen::Matrix3f along_z = blender_bone_rotation({0, 0, 1}, 0);
  EXPECT_TRUE(along_z.col(0).isApprox(Vector3f(1, 0, 0), 1e-6f));
  EXPECT_TRUE(along_z.col(2).isApprox(Vector3f(0, -1, 0), 1e-6f));
  // Straight down −Y: the 180° turn about Z.
  EXPECT_TRUE(blender_bone_rotation({0, -1, 0}, 0).isApprox(Vector3f(-1, -1, 1).asDiagonal().toDenseMatrix(), 1e-6f));
  // Roll 90° about the bone (+Z here) turns its X axis from +X to +Y.
  const Eigen::Matrix3f rolled = blender_bone_rotation({0, 0, 1}, 1.5707963f);
  EXPECT_TRUE(rolled.col(0).isApprox(Vector3f(0, 1, 0), 1e-5f));
  EXPECT_TRUE(rolled.col(1).isApprox(Vector3f(0, 0, 1), 1e-5f));
  for (const auto& m : {along_x, along_z, rolled}) EXPECT_NEAR(m.determinant(), 1.0f, 1e-5f);
}

TEST(RigDescription, FkPutsEveryJointAtItsHeadWithBlendersAxes) {
  std::vector<BoneDescription> bones = {
      {"root", -1, {0, 0, 1}, {0, 0, 1.2f}, 0.3f},
      {"child", 0, {0.1f, 0.2f, 1.3f}, {0.5f, 0.2f, 1.1f}, -0.7f},
      {"down", 1, {0.5f, 0.2f, 1.1f}, {0.5f, -0.8f, 1.1f}, 0.0f},
  };
  const Rig rig = rig_from_description(bones, "armature");
  const auto world = world_transforms(rig);
  for (size_t i = 0; i < bones.size(); ++i) {
    EXPECT_TRUE(world[i].translation().isApprox(bones[i].head, 1e-5f)) << i;
    EXPECT_TRUE(world[i].linear().isApprox(blender_bone_rotation(bones[i].tail - bones[i].head, bones[i].roll), 1e-5f)) << i;
  }
}

TEST(RigDescription, SolverRetargetsADescribedHumanoid) {
  // The synthetic T-pose humanoid, re-described as Blender bones (tail = the child's head).
  const auto synthetic = test::make_synthetic_rig({});
  const auto positions = world_positions(synthetic.rig);
  std::vector<BoneDescription> bones;
  for (size_t j = 0; j < synthetic.rig.joints.size(); ++j) {
    Vector3f tail = positions[j] + Vector3f(0, 0.05f, 0);
    for (size_t c = 0; c < synthetic.rig.joints.size(); ++c)
      if (synthetic.rig.joints[c].parent == static_cast<int>(j)) tail = positions[c];
    bones.push_back({synthetic.rig.joints[j].name, synthetic.rig.joints[j].parent, positions[j], tail, 0.1f * j});
  }
  const Rig rig = rig_from_description(bones, "armature");
  const BoneMap map = detect_bone_map(rig.addresses(), "armature");
  EXPECT_NO_THROW(RetargetSolver(rig, map, "armature"));
}

TEST(RigDescription, BadDescriptionsNameTheBone) {
  auto message = [](std::vector<BoneDescription> bones) {
    try {
      rig_from_description(bones, "armature");
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("(no InputError)");
  };
  EXPECT_NE(message({{"a", 0, {0, 0, 0}, {0, 1, 0}, 0}}).find("bones[0].parent"), std::string::npos);
  EXPECT_NE(message({{"a", -1, {0, 0, 0}, {0, 0, 0}, 0}}).find("same place"), std::string::npos);
  EXPECT_NE(message({{"a", -1, {0, 0, 0}, {0, 1, 0}, 0}, {"a", 0, {0, 1, 0}, {0, 2, 0}, 0}}).find("bones[1].name"),
            std::string::npos);
}

}  // namespace
}  // namespace gesturegen
