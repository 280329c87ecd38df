// BVH reading: hierarchy, channels in any order and count, End Sites, forward kinematics against
// positions the test computes itself, interpolation between frames, and errors with line numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "core/common/input_error.h"
#include "core/data/bvh_reader.h"
#include "test_support/bvh_fixture.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

using test::FixtureJoint;

// A three-joint chain whose middle joint carries `channels`, posed with distinct angles.
std::vector<FixtureJoint> chain(const std::vector<std::string>& channels) {
  return {{"Root", -1, {1, 2, 3}, {"Xposition", "Yposition", "Zposition", "Yrotation", "Xrotation", "Zrotation"}, {}},
          {"Mid", 0, {0, 5, 0}, channels, {}},
          {"Tip", 1, {0, 0, 4}, {"Xrotation", "Yrotation", "Zrotation"}, Eigen::Vector3d(2, 1, 0)}};
}

std::vector<double> values_for(const std::vector<FixtureJoint>& joints) {
  // Distinct, not-small angles per channel so that any wrong order shows.
  std::vector<double> values;
  double angle = 17;
  for (const FixtureJoint& j : joints)
    for (const std::string& c : j.channels) {
      if (c == "Xposition") values.push_back(0.5);
      else if (c == "Yposition") values.push_back(7.25);
      else if (c == "Zposition") values.push_back(-1.5);
      else values.push_back(angle), angle = -1.7 * angle + 11;
    }
  return values;
}

void expect_fk_matches(const std::vector<FixtureJoint>& joints, const std::string& label) {
  const std::vector<double> values = values_for(joints);
  const BvhMotion motion = parse_bvh(test::bvh_text(joints, {values}, 1.0 / 30), "chain.bvh");
  ASSERT_EQ(motion.joint_count(), 3) << label;
  const BvhWorldPositions world = forward_kinematics(motion, motion.local_poses(0));
  const std::vector<Eigen::Vector3d> expected = test::fixture_positions(joints, values);
  for (int j = 0; j < 3; ++j)
    EXPECT_LT((world.joints[j] - expected[j]).norm(), 1e-9) << label << " joint " << joints[j].name;
  // The End Site hangs off Tip, rotated by Tip's world rotation: Tip's channels are X Y Z.
  Eigen::Matrix3d tip_world = Eigen::Matrix3d::Identity();
  size_t column = 0;
  for (const FixtureJoint& j : joints) {
    Eigen::Matrix3d local = Eigen::Matrix3d::Identity();
    for (const std::string& c : j.channels) local = local * test::channel_rotation(c, values[column++]);
    tip_world = tip_world * local;
  }
  ASSERT_TRUE(world.end_sites[2].has_value());
  EXPECT_LT((*world.end_sites[2] - (expected[2] + tip_world * Eigen::Vector3d(2, 1, 0))).norm(), 1e-9) << label;
  EXPECT_FALSE(world.end_sites[0].has_value());
}

TEST(BvhReader, ForwardKinematicsMatchesEveryRotationOrderWithThreeOrSixChannels) {
  std::vector<std::string> order = {"Xrotation", "Yrotation", "Zrotation"};
  int orders = 0;
  do {
    ++orders;
    expect_fk_matches(chain(order), "3 channels " + order[0] + order[1] + order[2]);
    std::vector<std::string> six = {"Xposition", "Yposition", "Zposition"};
    six.insert(six.end(), order.begin(), order.end());
    expect_fk_matches(chain(six), "6 channels, positions first");
    std::vector<std::string> mixed = {order[0], "Zposition", order[1], "Xposition", order[2], "Yposition"};
    expect_fk_matches(chain(mixed), "6 channels, interleaved");
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(orders, 6);
}

TEST(BvhReader, PositionChannelReplacesOnlyItsComponentOfTheOffset) {
  // Mid has only Yposition: x and z of its offset stay, y is the channel's value.
  std::vector<FixtureJoint> joints = chain({"Yposition", "Zrotation"});
  joints[1].offset = {3, 5, -2};
  const BvhMotion motion = parse_bvh(test::bvh_text(joints, {{0, 0, 0, 0, 0, 0, 9.5, 0, 0, 0, 0}}, 0.1), "p.bvh");
  const BvhWorldPositions world = forward_kinematics(motion, motion.local_poses(0));
  EXPECT_LT((world.joints[1] - Eigen::Vector3d(3, 9.5, -2)).norm(), 1e-12);
  EXPECT_LT((world.joints[2] - Eigen::Vector3d(3, 9.5, 2)).norm(), 1e-12);
}

TEST(BvhReader, ReadsHeaderValuesChannelsAndZeroChannelJoints) {
  std::vector<FixtureJoint> joints = chain({});  // Mid has CHANNELS 0 and a zero-length offset
  joints[1].offset = Eigen::Vector3d::Zero();
  const BvhMotion motion = parse_bvh(test::bvh_text(joints, {std::vector<double>(9, 1.0), std::vector<double>(9, 2.0)}, 0.025), "z.bvh");
  EXPECT_EQ(motion.frame_count(), 2);
  EXPECT_EQ(motion.channel_count(), 9);
  EXPECT_DOUBLE_EQ(motion.frame_time_s, 0.025);
  EXPECT_DOUBLE_EQ(motion.fps(), 40.0);
  EXPECT_EQ(motion.first_column[2], 6);
  EXPECT_EQ(motion.rig.joints[2].parent, 1);
  EXPECT_EQ(motion.joint_index("Tip"), 2);
  EXPECT_EQ(motion.joint_index("#1"), 1);
  EXPECT_EQ(motion.joint_index("Nope"), -1);
  EXPECT_DOUBLE_EQ(motion.values(1, 8), 2.0);
}

TEST(BvhReader, SamplingBetweenFramesSlerpsRotationsAndLerpsTranslations) {
  const std::vector<FixtureJoint> joints = {{"Root", -1, {0, 0, 0}, {"Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"}, {}},
                                            {"Arm", 0, {10, 0, 0}, {"Zrotation", "Xrotation", "Yrotation"}, Eigen::Vector3d(5, 0, 0)}};
  const BvhMotion motion = parse_bvh(
      test::bvh_text(joints, {{0, 0, 0, 0, 0, 0, 0, 0, 0}, {4, 0, 0, 0, 0, 0, 80, 0, 0}}, 0.5), "s.bvh");
  const auto poses = sample_local_poses(motion, 0.125);  // a quarter of the way
  EXPECT_NEAR(poses[0].translation.x(), 1.0, 1e-12);
  const double angle = Eigen::AngleAxisd(poses[1].rotation).angle() * 180 / M_PI;
  EXPECT_NEAR(angle, 20.0, 1e-9);
  const auto end = forward_kinematics(motion, poses).end_sites[1];
  const double r = 20.0 * M_PI / 180;
  EXPECT_LT((*end - Eigen::Vector3d(11 + 5 * std::cos(r), 5 * std::sin(r), 0)).norm(), 1e-9);
  // Clamped outside the stored frames.
  EXPECT_NEAR(sample_local_poses(motion, 9.0)[0].translation.x(), 4.0, 1e-12);
  EXPECT_NEAR(sample_local_poses(motion, -1.0)[0].translation.x(), 0.0, 1e-12);
}

// Parses `text` and returns the InputError message (fails the test when nothing is thrown).
std::string error_of(const std::string& text) {
  try {
    parse_bvh(text, "bad.bvh");
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return {};
}

const char* kSmall =
    "HIERARCHY\n"                                          // 1
    "ROOT Hips\n"                                          // 2
    "{\n"                                                  // 3
    "  OFFSET 0 0 0\n"                                     // 4
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
    "  JOINT Chest\n"                                      // 6
    "  {\n"                                                // 7
    "    OFFSET 0 10 0\n"                                  // 8
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"       // 9
    "    End Site\n"                                       // 10
    "    {\n"                                              // 11
    "      OFFSET 0 5 0\n"                                 // 12
    "    }\n"                                              // 13
    "  }\n"                                                // 14
    "}\n"                                                  // 15
    "MOTION\n"                                             // 16
    "Frames: 3\n"                                          // 17
    "Frame Time: 0.0333333\n"                              // 18
    "0 90 0 0 0 0 1 2 3\n"                                 // 19
    "0 90 0 0 0 0 1 2 3\n"                                 // 20
    "0 90 0 0 0 0 1 2 3\n";                                // 21

TEST(BvhReader, TheSmallFileParses) {
  const BvhMotion motion = parse_bvh(kSmall, "small.bvh");
  EXPECT_EQ(motion.frame_count(), 3);
  EXPECT_EQ(motion.joint_names(), (std::vector<std::string>{"Hips", "Chest"}));
}

TEST(BvhReader, TruncatedMotionNamesTheFileAndTheLastLine) {
  std::string text = kSmall;
  text = text.substr(0, text.rfind("0 90 0 0 0 0 1 2 3\n"));  // drop the last frame line
  const std::string message = error_of(text);
  EXPECT_NE(message.find("bad.bvh"), std::string::npos) << message;
  EXPECT_NE(message.find("line 20"), std::string::npos) << message;
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
}

TEST(BvhReader, TruncatedHierarchyIsAnError) {
  const std::string text = std::string(kSmall).substr(0, std::string(kSmall).find("    End Site"));
  const std::string message = error_of(text);
  EXPECT_NE(message.find("ends too early"), std::string::npos) << message;
}

TEST(BvhReader, WrongValueCountOnAFrameLineNamesThatLine) {
  std::string text = kSmall;
  text.replace(text.rfind("0 90 0 0 0 0 1 2 3\n"), 19, "0 90 0 0 0 0 1 2\n");
  const std::string message = error_of(text);
  EXPECT_NE(message.find("line 21"), std::string::npos) << message;
  EXPECT_NE(message.find("8 values"), std::string::npos) << message;
  EXPECT_NE(message.find("9 channels"), std::string::npos) << message;
}

TEST(BvhReader, UnknownChannelNameNamesItsLine) {
  std::string text = kSmall;
  text.replace(text.find("Zrotation Xrotation Yrotation\n    End"), 9, "Wrotation");
  const std::string message = error_of(text);
  EXPECT_NE(message.find("line 9"), std::string::npos) << message;
  EXPECT_NE(message.find("Wrotation"), std::string::npos) << message;
}

TEST(BvhReader, NonNumberAndBadHeadersAreErrors) {
  std::string text = kSmall;
  text.replace(text.find("1 2 3\n"), 1, "nan");
  EXPECT_NE(error_of(text).find("line 19"), std::string::npos);
  std::string no_time = kSmall;
  no_time.replace(no_time.find("0.0333333"), 9, "0");
  EXPECT_NE(error_of(no_time).find("line 18"), std::string::npos);
  EXPECT_NE(error_of(std::string(kSmall) + "1 2 3 4 5 6 7 8 9\n").find("line 22"), std::string::npos);
  EXPECT_NE(error_of("").find("bad.bvh"), std::string::npos);
  std::string three = kSmall;
  three.replace(three.find("CHANNELS 3"), 10, "CHANNELS 7");
  EXPECT_NE(error_of(three).find("line 9"), std::string::npos);
}

TEST(BvhReader, ReadsFromDiskWithCrLfAndNamesAMissingFile) {
  const auto dir = test::scratch_dir("bvh-reader");
  std::string crlf;
  for (char c : std::string(kSmall)) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  std::ofstream(dir / "crlf.bvh", std::ios::binary) << crlf;
  EXPECT_EQ(read_bvh(dir / "crlf.bvh").frame_count(), 3);
  EXPECT_THROW(read_bvh(dir / "missing.bvh"), InputError);
}

}  // namespace
}  // namespace gesturegen
