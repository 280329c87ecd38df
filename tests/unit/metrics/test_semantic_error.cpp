// The semantic error (core/metrics/semantic_error.h): hold windows from provenance, the angle of
// the four arm bones, either hand for one-handed gestures, and the still-pose baseline — each
// against answers worked out here by hand.
#include <cmath>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/metrics/semantic_error.h"

namespace gesturegen {
namespace {

Eigen::Vector3f direction(double yaw_deg, double pitch_deg) {
  const double y = yaw_deg * M_PI / 180, p = pitch_deg * M_PI / 180;
  return Eigen::Vector3f(float(std::cos(p) * std::sin(y)), float(std::sin(p)), float(std::cos(p) * std::cos(y)));
}

// A frame whose 9 bones all point down (+y is down in the dataset frame), arms set apart.
PoseFrame frame_with_arms(const Eigen::Vector3f& l_upper, const Eigen::Vector3f& l_fore, const Eigen::Vector3f& r_upper,
                          const Eigen::Vector3f& r_fore) {
  PoseFrame f;
  for (int b = 0; b < ted10::kBoneCount; ++b) f.segment<3>(3 * b) = Eigen::Vector3f(0, 1, 0);
  f.segment<3>(12) = l_upper, f.segment<3>(15) = l_fore, f.segment<3>(21) = r_upper, f.segment<3>(24) = r_fore;
  return f;
}

PoseSequence repeat(const PoseFrame& f, int frames) {
  PoseSequence s(frames, ted10::kPoseDims);
  for (int i = 0; i < frames; ++i) s.row(i) = f;
  return s;
}

const Eigen::Vector3f kDown(0, 1, 0);

TEST(SemanticError, ArmAngleIsTheMeanOverTheFourArmBones) {
  const PoseFrame a = frame_with_arms(kDown, kDown, kDown, kDown);
  // Right forearm 60° forward, the others equal: (0 + 0 + 0 + 60) / 4.
  const PoseFrame b = frame_with_arms(kDown, kDown, kDown, direction(0, 30));
  EXPECT_NEAR(arm_angle_deg(a, b), 15.0, 1e-4);
  // The head and spine bones do not count.
  PoseFrame c = a;
  c.segment<3>(0) = Eigen::Vector3f(1, 0, 0);
  EXPECT_NEAR(arm_angle_deg(a, c), 0.0, 1e-6);
}

TEST(SemanticError, MirrorSwapsTheArmsAndFlipsX) {
  const PoseFrame f = frame_with_arms(direction(-40, 10), direction(-20, 0), direction(30, 5), direction(10, -5));
  const PoseFrame m = mirrored(f);
  // The mirrored left upper arm is the right one with x negated.
  EXPECT_NEAR(m[12], -f[21], 1e-7);
  EXPECT_NEAR(m[13], f[22], 1e-7);
  EXPECT_NEAR(m[14], f[23], 1e-7);
  EXPECT_NEAR(m[24], -f[15], 1e-7);
  EXPECT_TRUE(mirrored(m).isApprox(f));
}

TEST(SemanticError, HoldWindowsComeFromStrokeEndToHoldEndAndSkipBeats) {
  const nlohmann::json provenance = {
      {"gestures",
       {{{"gesture", "deixis"}, {"arms", "right"}, {"stroke_end", 1.0}, {"hold_end", 1.5}},
        {{"gesture", "beat"}, {"arms", "left"}, {"stroke_end", 2.0}, {"hold_end", 2.1}},
        {{"gesture", "size_big"}, {"arms", "both"}, {"stroke_end", 3.01}, {"hold_end", 9.0}}}}};
  const auto windows = hold_windows(provenance, 100, 15.0, "test");
  ASSERT_EQ(windows.size(), 2u);
  EXPECT_EQ(windows[0].gesture, "deixis");
  EXPECT_TRUE(windows[0].one_handed);
  EXPECT_EQ(windows[0].first_frame, 15);   // 1.0 s · 15
  EXPECT_EQ(windows[0].last_frame, 22);    // ⌊1.5 · 15⌋
  EXPECT_FALSE(windows[1].one_handed);
  EXPECT_EQ(windows[1].first_frame, 46);   // ⌈3.01 · 15⌉ = ⌈45.15⌉
  EXPECT_EQ(windows[1].last_frame, 99);    // clipped to the clip's last frame
  EXPECT_TRUE(hold_windows(nlohmann::json::object(), 100, 15.0, "test").empty());
}

TEST(SemanticError, MalformedProvenanceIsAnInputErrorNamingTheEntry) {
  const nlohmann::json bad = {{"gestures", {{{"gesture", "self"}, {"stroke_end", "soon"}, {"hold_end", 1.0}}}}};
  try {
    hold_windows(bad, 50, 15.0, "clip.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gestures[0]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stroke_end"), std::string::npos) << e.what();
  }
}

TEST(SemanticError, TimesFarOutsideTheClipGiveNoWindowAndNoUndefinedCast) {
  // 1e300 s · 15 fps does not fit an int: the frame is clamped to the clip before the cast.
  const nlohmann::json provenance = {
      {"gestures",
       {{{"gesture", "deixis"}, {"stroke_end", 1e300}, {"hold_end", 1e301}},
        {{"gesture", "size_big"}, {"stroke_end", -1e300}, {"hold_end", 1.0}}}}};
  const auto windows = hold_windows(provenance, 100, 15.0, "test");
  ASSERT_EQ(windows.size(), 1u);
  EXPECT_EQ(windows[0].gesture, "size_big");
  EXPECT_EQ(windows[0].first_frame, 0);
  EXPECT_EQ(windows[0].last_frame, 15);
  const nlohmann::json typed = {{"gestures", {{{"gesture", "deixis"}, {"arms", 2}, {"stroke_end", 1}, {"hold_end", 2}}}}};
  try {
    hold_windows(typed, 50, 15.0, "clip.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "clip.json: provenance.gestures[0].arms: must be a string, not number");
  }
}

TEST(SemanticError, OneHandedGesturesMayUseEitherHand) {
  // The truth points with the right arm; the model points with the left in the mirror image.
  const PoseFrame truth = frame_with_arms(kDown, kDown, direction(40, 60), direction(40, 70));
  const PoseFrame left_handed = mirrored(truth);
  const std::vector<HoldWindow> one = {{"deixis", true, 0, 9}}, two = {{"deixis", false, 0, 9}};
  SemanticErrorAccumulator either(frame_with_arms(kDown, kDown, kDown, kDown));
  either.add(repeat(left_handed, 10), repeat(truth, 10), one);
  EXPECT_NEAR(either.report().overall.error_deg, 0.0, 1e-3);
  // Scored as two-handed, the mirrored answer is wrong on both arms.
  SemanticErrorAccumulator both(frame_with_arms(kDown, kDown, kDown, kDown));
  both.add(repeat(left_handed, 10), repeat(truth, 10), two);
  EXPECT_GT(both.report().overall.error_deg, 20.0);
}

TEST(SemanticError, StillPoseBaselineAndRatioPerClassAndOverall) {
  // Two windows: a self window the model gets exactly, a question window it misses by 30° on
  // one forearm (7.5° mean); the still pose misses both by 60° on the right forearm (15°).
  const PoseFrame still = frame_with_arms(kDown, kDown, kDown, kDown);
  const PoseFrame truth = frame_with_arms(kDown, kDown, kDown, direction(0, 30));  // forearm 60° from down
  const PoseFrame close = frame_with_arms(kDown, kDown, kDown, direction(0, 0));   // 30° from the truth
  PoseSequence generated = repeat(truth, 20), reference = repeat(truth, 20);
  for (int f = 10; f < 20; ++f) generated.row(f) = close;
  SemanticErrorAccumulator accumulator(still);
  accumulator.add(generated, reference, {{"self", false, 2, 5}, {"question", false, 12, 17}});
  const SemanticErrorReport r = accumulator.report();
  EXPECT_EQ(r.overall.windows, 2);
  EXPECT_EQ(r.overall.frames, 4 + 6);
  EXPECT_NEAR(r.classes.at("self").error_deg, 0.0, 1e-3);
  EXPECT_NEAR(r.classes.at("question").error_deg, 7.5, 1e-3);
  EXPECT_NEAR(r.overall.error_deg, 3.75, 1e-3);            // windows weigh the same
  EXPECT_NEAR(r.overall.still_error_deg, 15.0, 1e-3);
  EXPECT_NEAR(r.overall.ratio(), 0.25, 1e-4);
  const nlohmann::json j = to_json(r);
  EXPECT_NEAR(j["ratio"].get<double>(), 0.25, 1e-4);
  EXPECT_EQ(j["classes"]["question"]["windows"].get<int>(), 1);
}

TEST(SemanticError, OnlyFramesAfterTheSeedOfASegmentCount) {
  // A segment covering clip frames 30–63 with a 4-frame seed: a window on clip frames 28–35
  // is scored on frames 34–35 only; one that ends inside the seed is skipped.
  const PoseFrame still = frame_with_arms(kDown, kDown, kDown, kDown);
  const PoseFrame up = frame_with_arms(kDown, kDown, kDown, direction(0, 30));
  SemanticErrorAccumulator accumulator(still);
  accumulator.add(repeat(still, 34), repeat(up, 34), {{"self", false, 28, 35}, {"emphasis", false, 20, 32}}, 30, 4);
  const SemanticErrorReport r = accumulator.report();
  EXPECT_EQ(r.overall.windows, 1);
  EXPECT_EQ(r.overall.frames, 2);
  EXPECT_NEAR(r.overall.error_deg, 15.0, 1e-3);
}

TEST(SemanticError, MeanPoseIsThePerBoneMeanDirection) {
  PoseSequence a = repeat(frame_with_arms(direction(90, 0), kDown, kDown, kDown), 3);
  PoseSequence b = repeat(frame_with_arms(direction(0, 0), kDown, kDown, kDown), 3);
  const PoseFrame mean = mean_pose_of({&a, &b});
  const Eigen::Vector3f expected = Eigen::Vector3f(1, 0, 1).normalized();
  EXPECT_TRUE(mean.segment<3>(12).transpose().isApprox(expected, 1e-6f));
  EXPECT_NEAR(mean.segment<3>(0).norm(), 1.0f, 1e-6f);
}

}  // namespace
}  // namespace gesturegen
