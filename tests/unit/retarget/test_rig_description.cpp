// Rigs from Blender-style descriptions (rest matrices in armature space, any bone order).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/common/input_error.h"
#include "retarget/retarget_solver.h"
#include "retarget/rig_description.h"
#include "synthetic_rigs.h"

namespace gesturegen {
namespace {

Eigen::Matrix4d rest(const Eigen::Vector3d& head, const Eigen::Quaterniond& rotation) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation.toRotationMatrix();
  m.topRightCorner<3, 1>() = head;
  return m;
}

std::string message_of(const std::vector<BoneRest>& bones) {
  try {
    rig_from_rest_matrices(bones, "armature");
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no InputError)";
}

TEST(RigDescription, FkPutsEveryJointBackAtItsRestMatrixWhateverTheBoneOrder) {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 0, 1)));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(-1.1, Eigen::Vector3d(1, 2, 0).normalized()));
  const Eigen::Quaterniond c(Eigen::AngleAxisd(2.0, Eigen::Vector3d(0, 1, 1).normalized()));
  // Children listed before their parents: the rig must come out parents-first.
  const std::vector<BoneRest> bones = {{"hand", 2, rest({0.5, 0.2, 1.1}, c)},
                                       {"root", -1, rest({0, 0, 1}, a)},
                                       {"arm", 1, rest({0.1, 0.2, 1.3}, b)}};
  const Rig rig = rig_from_rest_matrices(bones, "armature");
  ASSERT_EQ(rig.joints.size(), 3u);
  EXPECT_EQ(rig.joints[0].name, "root");
  EXPECT_EQ(rig.joints[1].name, "arm");
  EXPECT_EQ(rig.joints[2].name, "hand");
  EXPECT_EQ(rig.joints[2].parent, 1);
  EXPECT_EQ(rig.joints[2].source_index, 0);
  const auto world = world_transforms(rig);
  for (size_t k = 0; k < rig.joints.size(); ++k) {
    const Eigen::Matrix4d& expected = bones[size_t(rig.joints[k].source_index)].rest_world;
    EXPECT_TRUE(world[k].matrix().cast<double>().isApprox(expected, 1e-5)) << rig.joints[k].name;
  }
}

TEST(RigDescription, SolverRetargetsADescribedHumanoid) {
  // The synthetic humanoid with random bone axes, re-described by its rest matrices.
  test::SyntheticRigOptions options;
  options.orientation = test::SyntheticRigOptions::Orientation::Random;
  const auto synthetic = test::make_synthetic_rig(options);
  const auto world = world_transforms(synthetic.rig);
  std::vector<BoneRest> bones;
  for (size_t j = 0; j < synthetic.rig.joints.size(); ++j) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = world[j].rotation().cast<double>();
    m.topRightCorner<3, 1>() = world[j].translation().cast<double>();
    bones.push_back({synthetic.rig.joints[j].name, synthetic.rig.joints[j].parent, m});
  }
  const Rig rig = rig_from_rest_matrices(bones, "armature");
  const BoneMap map = detect_bone_map(rig.addresses(), "armature");
  EXPECT_NO_THROW(RetargetSolver(rig, map, "armature"));
}

TEST(RigDescription, BadDescriptionsNameTheBoneAndTheProblem) {
  const Eigen::Matrix4d identity = Eigen::Matrix4d::Identity();
  EXPECT_NE(message_of({}).find("no bones"), std::string::npos);
  EXPECT_NE(message_of({{"a", 3, identity}}).find("bones[0] (a).parent"), std::string::npos);
  EXPECT_NE(message_of({{"a", 1, identity}, {"b", 0, identity}}).find("cycle"), std::string::npos);
  EXPECT_NE(message_of({{"a", -1, identity}, {"a", 0, identity}}).find("bones[1].name"), std::string::npos);
  EXPECT_NE(message_of({{"", -1, identity}}).find("is empty"), std::string::npos);
  Eigen::Matrix4d scaled = identity;
  scaled(0, 0) = 2;
  EXPECT_NE(message_of({{"a", -1, scaled}}).find("no scale"), std::string::npos);
  Eigen::Matrix4d mirrored = identity;
  mirrored(2, 2) = -1;
  EXPECT_NE(message_of({{"a", -1, mirrored}}).find("no scale"), std::string::npos);
  Eigen::Matrix4d broken = identity;
  broken(1, 3) = std::nan("");
  EXPECT_NE(message_of({{"a", -1, broken}}).find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace gesturegen
