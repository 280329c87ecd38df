#include <cmath>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/metrics/diversity_metrics.h"

namespace gesturegen {
namespace {

// A sequence whose every bone vector moves by velocity(frame) (same for all 9 bones).
template <typename VelocityFn>
PoseSequence integrate(int frames, VelocityFn velocity, int moving_bones = ted10::kBoneCount) {
  PoseSequence y = PoseSequence::Zero(frames, ted10::kPoseDims);
  for (int b = 0; b < ted10::kBoneCount; ++b) bone_vector(y, 0, b) = Eigen::Vector3f(0, -1, 0);
  for (int p = 1; p < frames; ++p)
    for (int b = 0; b < ted10::kBoneCount; ++b)
      bone_vector(y, p, b) = bone_vector(y, p - 1, b) +
                             (b < moving_bones ? velocity(p) : Eigen::Vector3f::Zero());
  return y;
}

Eigen::Vector3f planar(double degrees, double speed = 0.01) {
  const double r = degrees * M_PI / 180.0;
  return Eigen::Vector3f(float(speed * std::cos(r)), float(speed * std::sin(r)), 0.0f);
}

TEST(AbsoluteDiversity, StraightLineMotionHasNoDirectionChange) {
  const PoseSequence y = integrate(20, [](int) { return planar(30); });
  EXPECT_DOUBLE_EQ(absolute_diversity(y, 90), 0.0);
  EXPECT_DOUBLE_EQ(absolute_diversity(y, 0.5), 0.0);
}

TEST(AbsoluteDiversity, ZigZagOfHundredDegreesCountsAt90ButNotAt120) {
  // Velocities alternate between 0° and 100° headings: every angle a_t is exactly 100°.
  const PoseSequence y = integrate(12, [](int p) { return planar(p % 2 ? 0.0 : 100.0); });
  EXPECT_DOUBLE_EQ(absolute_diversity(y, 90), 1.0);
  EXPECT_DOUBLE_EQ(absolute_diversity(y, 120), 0.0);
}

TEST(AbsoluteDiversity, KnownCountOverLMinusTwoAveragedOverBones) {
  // 10 frames → 9 velocities → 8 angles. Headings: 0,0,0,150,150,150,150,20,20 give angles
  // 0,0,150,0,0,0,130,0: two above 120°. Only 3 of the 9 bones move.
  const double headings[] = {0, 0, 0, 0, 150, 150, 150, 150, 20, 20};
  const PoseSequence y = integrate(10, [&](int p) { return planar(headings[p]); }, 3);
  EXPECT_NEAR(absolute_diversity(y, 120), (2.0 / 8.0) * 3.0 / 9.0, 1e-12);
  EXPECT_NEAR(absolute_diversity(y, 140), (1.0 / 8.0) * 3.0 / 9.0, 1e-12);
}

TEST(AbsoluteDiversity, StillPoseHasZeroVelocityAndGivesZeroNotNaN) {
  const PoseSequence still = integrate(15, [](int) { return Eigen::Vector3f::Zero(); });
  const double value = absolute_diversity(still, 90);
  EXPECT_FALSE(std::isnan(value));
  EXPECT_DOUBLE_EQ(value, 0.0);
}

TEST(AbsoluteDiversity, StopAndReverseCountsOnlyTheAngleBetweenMovingFrames) {
  // Headings 0, stop, 180: the angles involving the zero velocity count as no change,
  // and the denominator stays l − 2 = 3.
  const PoseSequence y = integrate(5, [](int p) {
    if (p == 1) return planar(0);
    if (p == 2) return Eigen::Vector3f(Eigen::Vector3f::Zero());
    return planar(180);
  });
  // angles: (v2,v1) involves zero → 0; (v3,v2) zero → 0; (v4,v3) 180° vs 180° → 0.
  EXPECT_DOUBLE_EQ(absolute_diversity(y, 90), 0.0);
  const PoseSequence z = integrate(5, [](int p) { return planar(p == 3 ? 180.0 : 0.0); });
  // headings 0,0,180,0 → angles 0,180,180 → 2 of 3.
  EXPECT_NEAR(absolute_diversity(z, 90), 2.0 / 3.0, 1e-12);
}

TEST(AbsoluteDiversity, FewerThanThreeFramesIsRefused) {
  EXPECT_THROW(absolute_diversity(integrate(2, [](int) { return planar(0); }), 90), InputError);
}

TEST(SynchronisationError, IsTheMeanSpeedDifference) {
  const PoseSequence slow = integrate(10, [](int) { return planar(0, 0.01); });
  const PoseSequence fast = integrate(10, [](int) { return planar(70, 0.03); });
  EXPECT_NEAR(synchronisation_error(fast, slow), 0.02, 1e-7);
  EXPECT_NEAR(synchronisation_error(slow, slow), 0.0, 1e-12);
  // Only 3 of 9 bones differing scales the mean accordingly.
  const PoseSequence partly = integrate(10, [](int) { return planar(0, 0.04); }, 3);
  const PoseSequence none = integrate(10, [](int) { return Eigen::Vector3f::Zero(); });
  EXPECT_NEAR(synchronisation_error(partly, none), 0.04 * 3.0 / 9.0, 1e-7);
}

TEST(SynchronisationError, UnequalLengthsAreRefused) {
  EXPECT_THROW(synchronisation_error(integrate(10, [](int) { return planar(0); }),
                                     integrate(11, [](int) { return planar(0); })),
               InputError);
}

TEST(DiversityAccumulator, SplitScoresAreMeansOverSegmentsAndEDivTheirRatio) {
  const PoseSequence reference = integrate(12, [](int) { return planar(0, 0.01); });
  const PoseSequence zigzag = integrate(12, [](int p) { return planar(p % 2 ? 0.0 : 100.0, 0.02); });
  const PoseSequence straight = integrate(12, [](int) { return planar(0, 0.04); });
  DiversityAccumulator accumulator({90.0, 120.0});
  accumulator.add(zigzag, reference);    // absdiv@90 = 1, e_syn = 0.01
  accumulator.add(straight, reference);  // absdiv@90 = 0, e_syn = 0.03
  const DiversityReport report = accumulator.report();
  EXPECT_EQ(report.segments, 2);
  EXPECT_NEAR(report.e_syn, 0.02, 1e-7);
  EXPECT_NEAR(report.e_absdiv.at(90), 0.5, 1e-12);
  EXPECT_NEAR(*report.e_div.at(90), 0.5 / 0.02, 1e-3);  // ratio of means, not mean of ratios
  EXPECT_NEAR(report.e_absdiv.at(120), 0.0, 1e-12);
}

TEST(DiversityAccumulator, GroundTruthAgainstItselfHasZeroSyncErrorAndUndefinedEDiv) {
  const PoseSequence y = integrate(12, [](int p) { return planar(p * 40.0); });
  const DiversityReport report = diversity_metrics(y, y);
  EXPECT_DOUBLE_EQ(report.e_syn, 0.0);
  EXPECT_FALSE(report.e_div.at(90).has_value());
  const auto json = to_json(report);
  EXPECT_TRUE(json["e_div"]["90"].is_null());
  EXPECT_TRUE(json["e_absdiv"].contains("120"));
}

TEST(DiversityAccumulator, EmptyReportAndBadThresholdsAreRefused) {
  DiversityAccumulator accumulator;
  EXPECT_THROW(accumulator.report(), InputError);
  EXPECT_THROW(DiversityAccumulator({200.0}), InputError);
}

TEST(ThresholdKey, PrintsIntegersWithoutDecimals) {
  EXPECT_EQ(threshold_key(90), "90");
  EXPECT_EQ(threshold_key(112.5), "112.5");
}

}  // namespace
}  // namespace gesturegen
