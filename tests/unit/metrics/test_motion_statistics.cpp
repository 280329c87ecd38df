// Motion statistics against answers known from how the test clips are built: arms turned by a
// fixed angle per frame, held at a fixed angle from straight down, raised in chosen frames.
#include <cmath>

#include <gtest/gtest.h>

#include "core/metrics/diversity_metrics.h"
#include "core/metrics/motion_statistics.h"
#include "test_support/input_error_of.h"
#include "test_support/wobbling_poses.h"

namespace gesturegen {
namespace {

double radians(double degrees) { return degrees * M_PI / 180.0; }

// `frames` copies of the ted10 mean pose (dataset frame, unit vectors).
PoseSequence mean_pose_clip(int frames) {
  PoseSequence poses(frames, ted10::kPoseDims);
  for (int t = 0; t < frames; ++t)
    for (int b = 0; b < ted10::kBoneCount; ++b) bone_vector(poses, t, b) = ted10::mean_dir_vec()[b].normalized();
  return poses;
}

// An upper arm `raise` degrees from straight down in the dataset frame (down is +y there), swung
// out sideways: towards the character's left (−x) for the left arm, its right (+x) for the right.
Eigen::Vector3f upper_arm_at(double raise, bool left) {
  const double side = left ? -1.0 : 1.0;
  return Eigen::Vector3d(side * std::sin(radians(raise)), std::cos(radians(raise)), 0.0).cast<float>();
}

// A forearm `angle` degrees from down, swung forwards (+z): turning it changes no upper arm.
Eigen::Vector3f forearm_at(double angle) {
  return Eigen::Vector3d(0.0, std::cos(radians(angle)), std::sin(radians(angle))).cast<float>();
}

MotionStatistics statistics_of(const PoseSequence& poses, CoordinateFrame frame = CoordinateFrame::Dataset) {
  MotionSamples samples;
  samples.add({poses, frame, 15.0}, "test clip");
  return motion_statistics(samples);
}

TEST(MotionStatistics, ArmBonesAreTheUpperArmsAndForearms) {
  EXPECT_EQ(ted10::bones()[ted10::kLeftUpperArm].parent, ted10::kLeftShoulder);
  EXPECT_EQ(ted10::bones()[ted10::kLeftUpperArm].child, ted10::kLeftElbow);
  EXPECT_EQ(ted10::bones()[ted10::kLeftForearm].child, ted10::kLeftWrist);
  EXPECT_EQ(ted10::bones()[ted10::kRightUpperArm].parent, ted10::kRightShoulder);
  EXPECT_EQ(ted10::bones()[ted10::kRightUpperArm].child, ted10::kRightElbow);
  EXPECT_EQ(ted10::bones()[ted10::kRightForearm].child, ted10::kRightWrist);
}

TEST(MotionStatistics, OneUpperArmTurningThreeDegreesAFrameIs45DegreesPerSecondOnThatBone) {
  // Only the left upper arm moves: 3° × 15 fps = 45 °/s on it, 0 on the other three bones, so the
  // left arm (two bones) averages 22.5 °/s and all four 11.25 °/s.
  PoseSequence poses = mean_pose_clip(30);
  for (int t = 0; t < 30; ++t) bone_vector(poses, t, ted10::kLeftUpperArm) = upper_arm_at(10.0 + 3.0 * t, true);
  const MotionStatistics s = statistics_of(poses);
  EXPECT_NEAR(s.left_arm_speed_deg_s, 22.5, 1e-4);
  EXPECT_NEAR(s.right_arm_speed_deg_s, 0.0, 1e-4);
  EXPECT_NEAR(s.arm_speed_deg_s, 11.25, 1e-4);
  EXPECT_FALSE(s.speed_balance.has_value()) << "a right arm that never moves has no balance";
}

TEST(MotionStatistics, FourBonesAtDifferentRatesAverageAsPredicted) {
  // Left upper arm 3°, right upper arm 2°, both forearms 1° per frame:
  //   left = (3 + 1) / 2 × 15 = 30 °/s, right = (2 + 1) / 2 × 15 = 22.5 °/s,
  //   all four = (3 + 1 + 2 + 1) / 4 × 15 = 26.25 °/s, balance = 30 / 22.5 = 4/3.
  PoseSequence poses = mean_pose_clip(40);
  for (int t = 0; t < 40; ++t) {
    bone_vector(poses, t, ted10::kLeftUpperArm) = upper_arm_at(5.0 + 3.0 * t, true);
    bone_vector(poses, t, ted10::kRightUpperArm) = upper_arm_at(5.0 + 2.0 * t, false);
    bone_vector(poses, t, ted10::kLeftForearm) = forearm_at(1.0 * t);
    bone_vector(poses, t, ted10::kRightForearm) = forearm_at(-1.0 * t);
  }
  const MotionStatistics s = statistics_of(poses);
  EXPECT_NEAR(s.left_arm_speed_deg_s, 30.0, 1e-4);
  EXPECT_NEAR(s.right_arm_speed_deg_s, 22.5, 1e-4);
  EXPECT_NEAR(s.arm_speed_deg_s, 26.25, 1e-4);
  ASSERT_TRUE(s.speed_balance.has_value());
  EXPECT_NEAR(*s.speed_balance, 4.0 / 3.0, 1e-5);
}

TEST(MotionStatistics, ArmsHeldAtAKnownRaiseGiveThatRaiseAndNoSpread) {
  PoseSequence poses = mean_pose_clip(20);
  for (int t = 0; t < 20; ++t) {
    bone_vector(poses, t, ted10::kLeftUpperArm) = upper_arm_at(35.0, true);
    bone_vector(poses, t, ted10::kRightUpperArm) = upper_arm_at(35.0, false);
  }
  const MotionStatistics s = statistics_of(poses);
  EXPECT_NEAR(s.raise_mean_deg, 35.0, 1e-4);
  EXPECT_NEAR(s.raise_sd_deg, 0.0, 1e-4);
  EXPECT_NEAR(s.arm_speed_deg_s, 0.0, 1e-9);
  EXPECT_EQ(s.raised_above_60_share, 0.0);
  EXPECT_EQ(s.near_rest_share, 0.0);
}

TEST(MotionStatistics, RaiseSpreadIsOverBothArms) {
  // Left always at 40°, right always at 20°: samples {40, 20} in equal numbers, mean 30, sd 10.
  PoseSequence poses = mean_pose_clip(10);
  for (int t = 0; t < 10; ++t) {
    bone_vector(poses, t, ted10::kLeftUpperArm) = upper_arm_at(40.0, true);
    bone_vector(poses, t, ted10::kRightUpperArm) = upper_arm_at(20.0, false);
  }
  const MotionStatistics s = statistics_of(poses);
  EXPECT_NEAR(s.raise_mean_deg, 30.0, 1e-4);
  EXPECT_NEAR(s.raise_sd_deg, 10.0, 1e-4);
}

TEST(MotionStatistics, FramesAboveSixtyAndNearRestAreCountedExactly) {
  // 20 frames, both arms at 30° by default. Left at 70° in frames 0–4, right at 65° in frames 3–7:
  // either arm above 60° in frames 0–7, 8 of 20. Both at 10° / 14° in frames 10–12 (near rest, 3
  // frames); frame 13 has the right arm at 16°, just outside.
  PoseSequence poses = mean_pose_clip(20);
  for (int t = 0; t < 20; ++t) {
    double left = 30.0, right = 30.0;
    if (t <= 4) left = 70.0;
    if (t >= 3 && t <= 7) right = 65.0;
    if (t >= 10 && t <= 12) left = 10.0, right = 14.0;
    if (t == 13) left = 10.0, right = 16.0;
    bone_vector(poses, t, ted10::kLeftUpperArm) = upper_arm_at(left, true);
    bone_vector(poses, t, ted10::kRightUpperArm) = upper_arm_at(right, false);
  }
  const MotionStatistics s = statistics_of(poses);
  EXPECT_DOUBLE_EQ(s.raised_above_60_share, 8.0 / 20.0);
  EXPECT_DOUBLE_EQ(s.near_rest_share, 3.0 / 20.0);
}

TEST(MotionStatistics, StraightDownIsTheClipsOwnDown) {
  // Arms straight down in the glTF frame point along −y; read as dataset-frame vectors they
  // would be straight up (180°). Each frame's own down gives 0°.
  PoseSequence poses = convert_frame(mean_pose_clip(5), CoordinateFrame::Dataset, CoordinateFrame::Gltf);
  for (int t = 0; t < 5; ++t) {
    bone_vector(poses, t, ted10::kLeftUpperArm) = Eigen::Vector3f(0, -1, 0);
    bone_vector(poses, t, ted10::kRightUpperArm) = Eigen::Vector3f(0, -1, 0);
  }
  const MotionStatistics s = statistics_of(poses, CoordinateFrame::Gltf);
  EXPECT_NEAR(s.raise_mean_deg, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(s.near_rest_share, 1.0);
  EXPECT_NEAR(statistics_of(poses, CoordinateFrame::Dataset).raise_mean_deg, 180.0, 1e-6);
}

TEST(MotionStatistics, ADatasetFrameClipAndItsGltfTwinGiveEqualFigures) {
  const PoseSequence dataset = test::wobbling_poses(60, 0.0);
  const PoseSequence gltf = convert_frame(dataset, CoordinateFrame::Dataset, CoordinateFrame::Gltf);
  const nlohmann::json a = to_json(statistics_of(dataset, CoordinateFrame::Dataset));
  const nlohmann::json b = to_json(statistics_of(gltf, CoordinateFrame::Gltf));
  for (const auto& [key, value] : a.items()) EXPECT_NEAR(value.get<double>(), b[key].get<double>(), 1e-9) << key;
  EXPECT_GT(a["arm_speed_deg_s"].get<double>(), 10.0) << "the test clip must move";
}

TEST(MotionStatistics, JitterIsEAbsDivAt90PooledOverEveryReversal) {
  const PoseSequence short_clip = test::wobbling_poses(10, 0.5), long_clip = test::wobbling_poses(30, 1.5);
  MotionSamples samples;
  samples.add({short_clip, CoordinateFrame::Dataset, 15.0}, "short");
  EXPECT_DOUBLE_EQ(motion_statistics(samples).jitter_e_absdiv_90, absolute_diversity(short_clip, 90.0));
  samples.add({long_clip, CoordinateFrame::Dataset, 15.0}, "long");
  // Each clip's reversals over its own l − 2 = 8 and 28 velocity-direction changes.
  const double pooled = (absolute_diversity(short_clip, 90.0) * 8 + absolute_diversity(long_clip, 90.0) * 28) / 36;
  EXPECT_NEAR(motion_statistics(samples).jitter_e_absdiv_90, pooled, 1e-12);
  EXPECT_GT(pooled, 0.0) << "the test clips must reverse";
}

TEST(MotionStatistics, StepsNeverCrossFromOneClipIntoTheNext) {
  // Two still clips in different poses: pooled, nothing moves, though their poses differ.
  PoseSequence first = mean_pose_clip(5), second = mean_pose_clip(5);
  for (int t = 0; t < 5; ++t) bone_vector(second, t, ted10::kLeftUpperArm) = upper_arm_at(80.0, true);
  MotionSamples samples;
  samples.add({first, CoordinateFrame::Dataset, 15.0}, "first");
  samples.add({second, CoordinateFrame::Dataset, 15.0}, "second");
  const MotionStatistics s = motion_statistics(samples);
  EXPECT_EQ(s.clips, 2);
  EXPECT_EQ(s.frames, 10);
  EXPECT_NEAR(s.arm_speed_deg_s, 0.0, 1e-9);
  EXPECT_EQ(samples.left_speed_deg_s().size(), 8u);
}

TEST(MotionStatistics, RefusesTooShortClipsOtherRatesAndNothing) {
  MotionSamples samples;
  EXPECT_NE(test::input_error_of([&] { samples.add({mean_pose_clip(2), CoordinateFrame::Dataset, 15.0}, "two.clip.json"); })
                .find("two.clip.json: dir_vecs: has 2 frames"),
            std::string::npos);
  EXPECT_NE(test::input_error_of([&] { samples.add({mean_pose_clip(9), CoordinateFrame::Dataset, 30.0}, "fast.clip.json"); })
                .find("fast.clip.json: fps: is 30"),
            std::string::npos);
  EXPECT_NE(test::input_error_of([&] { motion_statistics(samples); }).find("no clip"), std::string::npos);
}

}  // namespace
}  // namespace gesturegen
