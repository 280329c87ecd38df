// Which matched entries play, where and on which arms (core/gesture_dictionary/dictionary_schedule.h),
// and how the motion follows them (dictionary_compositing.h).
#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/gesture_dictionary/dictionary_compositing.h"
#include "core/gesture_dictionary/dictionary_schedule.h"
#include "core/metrics/semantic_error.h"
#include "tests/unit/gesture_dictionary/dictionary_fixtures.h"

namespace gesturegen {
namespace {

PhraseMatch said(size_t entry, size_t word) { return {entry, word, 1, true, 1.f}; }

// In double, by atan2: acos of a float dot product near 1 is good to 0.02° only.
double angle_deg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const Eigen::Vector3d x = a.cast<double>().normalized(), y = b.cast<double>().normalized();
  return std::atan2(x.cross(y).norm(), x.dot(y)) * 180.0 / M_PI;
}

TEST(DictionarySchedule, TheStrokeLandsOnTheOnsetShiftedByTheOffsetAndIsCutToTheSpeech) {
  GestureDictionary dictionary;
  dictionary.entries.push_back(test::wobbling_entry("a", 10, 4));
  dictionary.entries[0].offset = -2;
  const std::vector<SpokenWord> words = {{"a", 3, 6}, {"a", 40, 44}, {"a", 60, 62}};
  const auto schedule = schedule_entries(dictionary, {said(0, 0), said(0, 1), said(0, 2)}, words, 50);
  ASSERT_EQ(schedule.played.size(), 2u);
  const PlayedEntry& first = schedule.played[0];
  EXPECT_EQ(first.stroke_frame, 1);  // onset 3, offset −2
  EXPECT_EQ(first.start, 0);         // it would begin at frame −3: its first 3 frames are cut
  EXPECT_EQ(first.motion_start, 3);
  EXPECT_EQ(first.end, 7);
  EXPECT_EQ(schedule.played[1].start, 34);
  EXPECT_EQ(schedule.played[1].end, 44);
  ASSERT_EQ(schedule.unplayed.size(), 1u);  // the third stroke, frame 58, is after the speech
  EXPECT_NE(schedule.unplayed[0].reason.find("frame 58 of 50"), std::string::npos);
}

TEST(DictionarySchedule, TheEarlierEntryFinishesItsStrokeThenTheNextOnesPreparationStarts) {
  GestureDictionary dictionary;
  dictionary.entries.push_back(test::wobbling_entry("a", 12, 3));
  dictionary.entries.push_back(test::wobbling_entry("b", 12, 6, 1.5));
  const std::vector<SpokenWord> words = {{"a", 10, 14}, {"b", 15, 19}};
  const auto schedule = schedule_entries(dictionary, {said(0, 0), said(1, 1)}, words, 60);
  ASSERT_EQ(schedule.played.size(), 2u);
  EXPECT_TRUE(schedule.unplayed.empty());
  // a: frames 7..19 with its stroke at 10; b: 9..21 with its stroke at 15. a plays to 10 inclusive.
  EXPECT_EQ(schedule.played[0].start, 7);
  EXPECT_EQ(schedule.played[0].end, 11);
  EXPECT_EQ(schedule.played[1].start, 11);
  EXPECT_EQ(schedule.played[1].motion_start, 2);  // b's frames 0 and 1 are dropped
  EXPECT_EQ(schedule.played[1].end, 21);
}

TEST(DictionarySchedule, WithNoRoomTheStrongerPlaysAndTheOtherIsReported) {
  GestureDictionary dictionary;
  dictionary.entries.push_back(test::wobbling_entry("big", 8, 3));
  dictionary.entries.push_back(test::wobbling_entry("big", 8, 3, 2.0));
  dictionary.entries[0].strength = 0.5f;
  const std::vector<SpokenWord> words = {{"big", 10, 14}};
  const auto schedule = schedule_entries(dictionary, {said(0, 0), said(1, 0)}, words, 40);
  ASSERT_EQ(schedule.played.size(), 1u);
  EXPECT_EQ(schedule.played[0].match.entry, 1u);
  ASSERT_EQ(schedule.unplayed.size(), 1u);
  EXPECT_EQ(schedule.unplayed[0].entry, 0u);
  EXPECT_NE(schedule.unplayed[0].reason.find("entry 1"), std::string::npos);
}

TEST(DictionarySchedule, EntriesOnDifferentArmsPlayTogetherAndEitherTakesTheFreeArm) {
  GestureDictionary dictionary;
  dictionary.entries.push_back(test::wobbling_entry("left", 10, 3));
  dictionary.entries[0].hand = GestureHand::Left;
  dictionary.entries.push_back(test::wobbling_entry("any", 10, 3, 1.0));
  dictionary.entries[1].hand = GestureHand::Either;
  const GestureHand own = active_hand(dictionary.entries[1].dir_vecs);
  dictionary.entries[0].hand = own;  // the first entry takes the second one's own arm
  const std::vector<SpokenWord> words = {{"left", 10, 14}, {"any", 10, 14}, {"any", 40, 44}};
  const auto schedule = schedule_entries(dictionary, {said(0, 0), said(1, 1), said(1, 2)}, words, 60);
  ASSERT_EQ(schedule.played.size(), 3u);
  EXPECT_TRUE(schedule.unplayed.empty());
  EXPECT_NE(schedule.played[1].arms, own);  // busy: mirrored onto the other arm
  EXPECT_TRUE(schedule.played[1].mirrored);
  EXPECT_EQ(schedule.played[1].start, 7);   // and not cut: it shares no arm
  EXPECT_EQ(schedule.played[2].arms, own);  // later the own arm is free again
  EXPECT_FALSE(schedule.played[2].mirrored);
}

TEST(DictionarySchedule, AnEnabledEntryThatIsNeverSaidIsReported) {
  GestureDictionary dictionary;
  dictionary.entries.push_back(test::wobbling_entry("spoken", 5, 1));
  dictionary.entries.push_back(test::wobbling_entry("unsaid", 5, 1));
  dictionary.entries.push_back(test::wobbling_entry("off", 5, 1));
  dictionary.entries[2].enabled = false;
  const auto schedule = schedule_entries(dictionary, {said(0, 0)}, {{"spoken", 4, 8}}, 30);
  ASSERT_EQ(schedule.unplayed.size(), 1u);
  EXPECT_EQ(schedule.unplayed[0].entry, 1u);
  EXPECT_EQ(schedule.unplayed[0].reason, "is never said");
}

TEST(DictionaryCompositing, AtStrengthOneTheArmsAreTheEntrysAndFarFromItTheGeneratorsOwn) {
  GestureDictionary dictionary;
  dictionary.entries.push_back(test::wobbling_entry("a", 10, 4, 3.0));
  const std::vector<SpokenWord> words = {{"a", 30, 34}};
  const auto schedule = schedule_entries(dictionary, {said(0, 0)}, words, 70);
  const PoseSequence generated = test::wobbling_poses(70, 0.0);
  PoseSequence out = generated;
  play_entries(out, dictionary, schedule);
  const PoseSequence& entry = dictionary.entries[0].dir_vecs;
  for (int t = 0; t < 70; ++t)
    for (int b = 0; b < ted10::kBoneCount; ++b) {
      const bool driven = b >= 3;  // both arms: clavicles, upper arms, forearms
      const Eigen::Vector3f got = bone_vector(out, t, b);
      EXPECT_NEAR(got.norm(), 1.f, 1e-5f);
      if (driven && t >= 26 && t < 36) {
        EXPECT_LT(angle_deg(got, bone_vector(entry, t - 26, b)), 1e-2) << t << " " << b;
      } else if (!driven || t < 26 - kDictionaryBlendFrames || t >= 36 + kDictionaryBlendFrames) {
        EXPECT_EQ(got, bone_vector(generated, t, b)) << t << " " << b;
      }
    }
  // Within the ramp the arm lies between the generator's and the entry's held first frame.
  const int t = 26 - 2, b = ted10::kRightForearm;
  const double to_generated = angle_deg(bone_vector(out, t, b), bone_vector(generated, t, b));
  const double to_entry = angle_deg(bone_vector(out, t, b), bone_vector(entry, 0, b));
  const double between = angle_deg(bone_vector(generated, t, b), bone_vector(entry, 0, b));
  EXPECT_NEAR(to_generated + to_entry, between, 1e-3);
  EXPECT_NEAR(blend_in_weight(2), 20.f / 27.f, 1e-6f);  // smoothstep(2/3) = (4/9)(3 − 4/3)
  EXPECT_GT(to_entry, 0);
}

TEST(DictionaryCompositing, ALowerStrengthMovesTheArmsPartWayAndAMirroredEntryPlaysOnTheOtherSide) {
  GestureDictionary dictionary;
  dictionary.entries.push_back(test::wobbling_entry("a", 10, 4, 3.0));
  dictionary.entries[0].strength = 0.5f;
  const auto schedule = schedule_entries(dictionary, {said(0, 0)}, {{"a", 30, 34}}, 70);
  const PoseSequence generated = test::wobbling_poses(70, 0.0);
  PoseSequence out = generated;
  play_entries(out, dictionary, schedule);
  const Eigen::Vector3f g = bone_vector(generated, 30, 7), e = bone_vector(dictionary.entries[0].dir_vecs, 4, 7);
  EXPECT_LT(angle_deg(bone_vector(out, 30, 7), (g + e).normalized()), 1e-3);  // halfway, for w = 0.5

  const PoseSequence mirror = played_motion(dictionary.entries[0], true);
  const PoseFrame expected = mirrored(PoseFrame(dictionary.entries[0].dir_vecs.row(4)));
  EXPECT_EQ(PoseFrame(mirror.row(4)), expected);
  EXPECT_EQ(driven_bones(GestureHand::Left), (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(driven_bones(GestureHand::Right), (std::vector<int>{6, 7, 8}));
}

}  // namespace
}  // namespace gesturegen
