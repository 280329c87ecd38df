#include <Eigen/LU>
#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/skeleton/coordinate_frame.h"
#include "core/skeleton/direction_vectors.h"
#include "core/skeleton/normalisation.h"

namespace gesturegen {
namespace {

TEST(Ted10, BonesFormATreeRootedAtTheSpineWithParentsFirst) {
  std::array<bool, ted10::kJointCount> placed{};
  placed[ted10::kSpine] = true;
  for (const ted10::Bone& bone : ted10::bones()) {
    EXPECT_TRUE(placed[bone.parent]) << "parent " << bone.parent << " used before it is placed";
    EXPECT_FALSE(placed[bone.child]) << "joint " << bone.child << " has two parents";
    placed[bone.child] = true;
  }
  for (bool p : placed) EXPECT_TRUE(p);
}

TEST(Ted10, MeanDirectionVectorsAreMeansOfUnitVectorsSoShorterThanOne) {
  // Measured: lengths 0.86 (forearms, which move most) to 0.97 (spine, shoulders).
  for (const Eigen::Vector3f& v : ted10::mean_dir_vec()) {
    EXPECT_GT(v.norm(), 0.85f);
    EXPECT_LT(v.norm(), 1.0f);
  }
}

TEST(Ted10, JointNamesRoundTrip) {
  for (int j = 0; j < ted10::kJointCount; ++j) EXPECT_EQ(ted10::joint_index(ted10::joint_names()[j]), j);
  EXPECT_EQ(ted10::joint_index("pelvis"), -1);
}

PoseSequence unit_mean_pose() {
  PoseSequence mean = mean_pose_frame();
  normalise_bone_vectors(mean);
  return mean;
}

TEST(DirectionVectors, MeanPoseRoundTripsThroughJointPositions) {
  const PoseSequence mean = unit_mean_pose();
  const JointPositions joints = joint_positions(mean, 0, 1.0f);
  const auto back = direction_vectors(joints);
  for (int i = 0; i < ted10::kPoseDims; ++i) EXPECT_NEAR(back(i), mean(0, i), 1e-5f);
  // Bone lengths are the ted10 means.
  for (const ted10::Bone& bone : ted10::bones())
    EXPECT_NEAR((joints[bone.child] - joints[bone.parent]).norm(), bone.mean_length, 1e-5f);
}

TEST(DirectionVectors, ScaledPositionsGiveTheSameUnitVectors) {
  const PoseSequence mean = unit_mean_pose();
  const auto back = direction_vectors(joint_positions(mean, 0, 100.0f, Eigen::Vector3f(3, 4, 5)));
  for (int i = 0; i < ted10::kPoseDims; ++i) EXPECT_NEAR(back(i), mean(0, i), 1e-4f);
}

TEST(DirectionVectors, ZeroLengthBoneIsRefusedNamingTheJoint) {
  JointPositions joints = joint_positions(mean_pose_frame(), 0);
  joints[ted10::kLeftWrist] = joints[ted10::kLeftElbow];
  try {
    direction_vectors(joints, "test.bvh");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("test.bvh"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("l_wrist"), std::string::npos);
  }
}

TEST(Normalisation, SubtractThenAddIsIdentityOnUnitVectors) {
  PoseSequence poses = PoseSequence::Random(5, ted10::kPoseDims);
  normalise_bone_vectors(poses);
  const PoseSequence back = add_mean_pose(subtract_mean_pose(poses));
  EXPECT_TRUE(back.isApprox(poses, 1e-5f));
}

TEST(Normalisation, AddMeanPoseAlwaysGivesUnitVectors) {
  const PoseSequence raw = PoseSequence::Random(7, ted10::kPoseDims) * 0.3f;
  const PoseSequence poses = add_mean_pose(raw);
  for (Eigen::Index f = 0; f < poses.rows(); ++f)
    for (int b = 0; b < ted10::kBoneCount; ++b) EXPECT_NEAR(bone_vector(poses, f, b).norm(), 1.0f, 1e-5f);
}

TEST(CoordinateFrame, MeanPoseInDatasetFrameHasHeadUpAndLeftAtMinusX) {
  const JointPositions joints = joint_positions(mean_pose_frame(), 0);
  EXPECT_LT(joints[ted10::kHead].y(), joints[ted10::kSpine].y());  // up is −y
  EXPECT_LT(joints[ted10::kLeftShoulder].x(), 0.0f);
  EXPECT_GT(joints[ted10::kRightShoulder].x(), 0.0f);
  // The body faces +z: the wrists are in front of the shoulders.
  EXPECT_GT(joints[ted10::kLeftWrist].z(), joints[ted10::kLeftShoulder].z());
  EXPECT_GT(joints[ted10::kRightWrist].z(), joints[ted10::kRightShoulder].z());
}

TEST(CoordinateFrame, ConvertedToGltfTheHeadIsAboveAndTheLeftShoulderAtPlusX) {
  const PoseSequence gltf = convert_frame(mean_pose_frame(), CoordinateFrame::Dataset, CoordinateFrame::Gltf);
  const JointPositions joints = joint_positions(gltf, 0);
  EXPECT_GT(joints[ted10::kHead].y(), joints[ted10::kSpine].y() + 0.4f);
  EXPECT_GT(joints[ted10::kNeck].y(), joints[ted10::kSpine].y());
  EXPECT_GT(joints[ted10::kLeftShoulder].x(), 0.1f);
  EXPECT_LT(joints[ted10::kRightShoulder].x(), -0.1f);
  // glTF characters face +z: the forearms reach forward.
  EXPECT_GT(joints[ted10::kLeftWrist].z(), joints[ted10::kLeftElbow].z());
  // A proper rotation (no mirroring): left stays the character's left.
  EXPECT_NEAR(frame_rotation(CoordinateFrame::Dataset, CoordinateFrame::Gltf).determinant(), 1.0f, 1e-6f);
}

TEST(CoordinateFrame, ConversionIsItsOwnInverseAndKeepsUnitLength) {
  PoseSequence poses = PoseSequence::Random(4, ted10::kPoseDims);
  normalise_bone_vectors(poses);
  const PoseSequence there = convert_frame(poses, CoordinateFrame::Dataset, CoordinateFrame::Gltf);
  const PoseSequence back = convert_frame(there, CoordinateFrame::Gltf, CoordinateFrame::Dataset);
  EXPECT_TRUE(back.isApprox(poses, 1e-6f));
  for (Eigen::Index f = 0; f < there.rows(); ++f)
    for (int b = 0; b < ted10::kBoneCount; ++b) EXPECT_NEAR(bone_vector(there, f, b).norm(), 1.0f, 1e-5f);
}

TEST(CoordinateFrame, NamesParse) {
  EXPECT_EQ(parse_frame_name("gltf"), CoordinateFrame::Gltf);
  EXPECT_EQ(parse_frame_name(frame_name(CoordinateFrame::Dataset)), CoordinateFrame::Dataset);
  EXPECT_FALSE(parse_frame_name("blender").has_value());
}

}  // namespace
}  // namespace gesturegen
