// A motion beside a reference: identical distributions are at distance 0 with ratios 1, clips of
// any lengths compare, and a still pose against another still pose is their squared distance.
#include <cmath>

#include <gtest/gtest.h>

#include "core/metrics/motion_comparison.h"
#include "test_support/wobbling_poses.h"

namespace gesturegen {
namespace {

MotionSamples samples_of(const PoseSequence& poses, CoordinateFrame frame = CoordinateFrame::Dataset) {
  MotionSamples samples;
  samples.add({poses, frame, 15.0}, "test clip");
  return samples;
}

TEST(MotionComparison, IdenticalDistributionsAreAtDistanceZeroWithRatiosOne) {
  // The same frames in another order and repeated twice have the same pose distribution.
  const PoseSequence clip = test::wobbling_poses(80, 0.0);
  PoseSequence twice(160, ted10::kPoseDims);
  twice << clip.colwise().reverse(), clip;
  const MotionComparison same = compare_motion(samples_of(clip), samples_of(clip));
  EXPECT_NEAR(same.pose_frechet_distance, 0.0, 1e-9);
  const nlohmann::json report = to_json(same);
  for (const auto& [key, ratio] : report["ratios"].items()) {
    if (report["reference"][key] == 0.0)
      EXPECT_TRUE(ratio.is_null()) << key;  // e.g. no frame near rest: 0 / 0
    else
      EXPECT_NEAR(ratio.get<double>(), 1.0, 1e-12) << key;
  }
  EXPECT_NEAR(report["ratios"]["arm_speed_deg_s"].get<double>(), 1.0, 1e-12);
  EXPECT_FALSE(report["ratios"].contains("frames")) << "counts have no ratio";
  // Other samples of the same distribution give the same covariance only to rounding, and the
  // square roots of its near-zero eigenvalues (the wobble spans few of the 27 dimensions) turn
  // 1e-12 into 1e-6: zero to the precision the distance has.
  EXPECT_NEAR(compare_motion(samples_of(clip), samples_of(twice)).pose_frechet_distance, 0.0, 1e-5);
}

TEST(MotionComparison, StillPosesAreAtTheirSquaredDistance) {
  // No spread on either side: the distance is |μ₁ − μ₂|² over the 27 components.
  PoseSequence a(10, ted10::kPoseDims), b(25, ted10::kPoseDims);
  const PoseSequence pose_a = test::wobbling_poses(1, 0.0), pose_b = test::wobbling_poses(1, 2.0);
  for (int t = 0; t < 10; ++t) a.row(t) = pose_a.row(0);
  for (int t = 0; t < 25; ++t) b.row(t) = pose_b.row(0);
  const double expected = (pose_a.row(0).cast<double>() - pose_b.row(0).cast<double>()).squaredNorm();
  EXPECT_NEAR(compare_motion(samples_of(a), samples_of(b)).pose_frechet_distance, expected, 1e-9);
  // The features are in the dataset frame whatever frame a clip is in.
  const PoseSequence b_gltf = convert_frame(b, CoordinateFrame::Dataset, CoordinateFrame::Gltf);
  EXPECT_NEAR(compare_motion(samples_of(a), samples_of(b_gltf, CoordinateFrame::Gltf)).pose_frechet_distance, expected,
              1e-9);
  EXPECT_GT(expected, 0.01);
}

TEST(MotionComparison, RatiosAreGeneratedOverReferenceAndNullWhereTheReferenceIsZero) {
  const PoseSequence moving = test::wobbling_poses(60, 0.0);
  PoseSequence still(30, ted10::kPoseDims);
  for (int t = 0; t < 30; ++t) still.row(t) = moving.row(0);
  const nlohmann::json report = to_json(compare_motion(samples_of(moving), samples_of(still)));
  EXPECT_TRUE(report["ratios"]["arm_speed_deg_s"].is_null());
  EXPECT_TRUE(report["ratios"]["speed_balance"].is_null());
  const nlohmann::json back = to_json(compare_motion(samples_of(still), samples_of(moving)));
  EXPECT_DOUBLE_EQ(back["ratios"]["arm_speed_deg_s"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(back["ratios"]["raise_mean_deg"].get<double>(),
                   back["generated"]["raise_mean_deg"].get<double>() / back["reference"]["raise_mean_deg"].get<double>());
  EXPECT_EQ(back["reference"]["frames"], 60);
  EXPECT_EQ(back["generated"]["frames"], 30);
}

}  // namespace
}  // namespace gesturegen
