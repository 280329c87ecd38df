// The gesture memory's rules (core/gesture_memory/): the words it keys, where a retrieved entry's
// motion lands, how its confidence falls off, what an entry weighs, and which entries a word finds.
#include <cmath>

#include <gtest/gtest.h>

#include "core/gesture_memory/gesture_retrieval.h"
#include "core/gesture_memory/gesture_track.h"
#include "core/gesture_memory/gesture_window.h"
#include "core/gesture_memory/spoken_words.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {
namespace {

// A window whose frame k holds the value 0.01 · (k + 1) in every coordinate (not unit vectors:
// placement moves numbers, it does not normalise them).
std::vector<float> marked_window(float scale = 1.f) {
  std::vector<float> w(size_t(kGestureWindowFrames) * ted10::kPoseDims);
  for (int k = 0; k < kGestureWindowFrames; ++k)
    for (int d = 0; d < ted10::kPoseDims; ++d) w[size_t(k * ted10::kPoseDims + d)] = scale * 0.01f * float(k + 1);
  return w;
}

// The track's motion at frame t with the mean pose added back: the raw coordinates placed there.
float raw_at(const GestureTrack& track, int t, int d) {
  return track.motion(t, d) + ted10::mean_dir_vec()[size_t(d / 3)][d % 3];
}

TEST(SpokenWords, ARunOfEqualFramesIsOneWordWithItsOnsetAndEnd) {
  const std::vector<std::string> frames = {"", "big", "big", "big", "", "", "tree", "tree", "tree", "big", ""};
  const auto words = spoken_words(frames);
  ASSERT_EQ(words.size(), 3u);
  EXPECT_EQ(words[0].word, "big");
  EXPECT_EQ(words[0].onset, 1);
  EXPECT_EQ(words[0].end, 4);
  EXPECT_EQ(words[1].word, "tree");
  EXPECT_EQ(words[1].onset, 6);
  EXPECT_EQ(words[2].word, "big");  // a new word right after another one starts where it does
  EXPECT_EQ(words[2].onset, 9);
  EXPECT_EQ(words[2].end, 10);
}

TEST(SpokenWords, APauseOfAThirdOfASecondOrTheWordLimitStartsANewPhrase) {
  std::vector<SpokenWord> words = {{"a", 0, 3}, {"b", 3 + kPhrasePauseFrames - 1, 10}, {"c", 10 + kPhrasePauseFrames, 16}};
  auto phrases = context_phrases(words);
  ASSERT_EQ(phrases.size(), 2u);
  EXPECT_EQ(phrases[0].begin, 0u);
  EXPECT_EQ(phrases[0].end, 2u);
  EXPECT_EQ(phrases[1].begin, 2u);
  EXPECT_EQ(phrases[1].end, 3u);
  words.clear();
  for (int i = 0; i < int(kPhraseMaxWords) + 3; ++i) words.push_back({"w", 2 * i, 2 * i + 2});
  phrases = context_phrases(words);
  ASSERT_EQ(phrases.size(), 2u);
  EXPECT_EQ(phrases[0].end - phrases[0].begin, kPhraseMaxWords);
  EXPECT_EQ(phrases[1].end - phrases[1].begin, 3u);
}

TEST(GestureWindow, TheTaperRampsInAndOutOverThreeFramesAndIsZeroOutside) {
  EXPECT_EQ(window_taper(-1), 0.f);
  EXPECT_EQ(window_taper(kGestureWindowFrames), 0.f);
  EXPECT_FLOAT_EQ(window_taper(0), 0.25f);
  EXPECT_FLOAT_EQ(window_taper(1), 0.5f);
  EXPECT_FLOAT_EQ(window_taper(2), 0.75f);
  EXPECT_FLOAT_EQ(window_taper(3), 1.f);
  EXPECT_FLOAT_EQ(window_taper(kGestureWindowFrames - 4), 1.f);
  EXPECT_FLOAT_EQ(window_taper(kGestureWindowFrames - 1), 0.25f);
}

TEST(GestureWindow, AWordSaidAtRestWeighsNothingAndOneBoneTurnedARightAngleDepartsTenDegrees) {
  PoseSequence clip = PoseSequence::Zero(5, ted10::kPoseDims);
  for (int f = 0; f < 5; ++f)
    for (int b = 0; b < ted10::kBoneCount; ++b) clip(f, 3 * b + 1) = 1.f;  // every bone straight along +y
  const PoseFrame rest = clip_rest_pose(clip);
  std::vector<float> window(size_t(kGestureWindowFrames) * ted10::kPoseDims, 0.f);
  for (int k = 0; k < kGestureWindowFrames; ++k)
    for (int b = 0; b < ted10::kBoneCount; ++b) window[size_t(k * ted10::kPoseDims + 3 * b + 1)] = 1.f;
  EXPECT_NEAR(window_departure_deg(window.data(), rest), 0.0, 1e-9);
  EXPECT_EQ(gesture_weight(0.0, 0.0), 0.f);
  const std::vector<float> at_rest = window;
  // One bone of nine turned 90° in every frame: a mean departure of 10°, half of the full 20°.
  for (int k = 0; k < kGestureWindowFrames; ++k) {
    window[size_t(k * ted10::kPoseDims + 3 * 5 + 0)] = 1.f;
    window[size_t(k * ted10::kPoseDims + 3 * 5 + 1)] = 0.f;
  }
  EXPECT_NEAR(window_departure_deg(window.data(), rest), 10.0, 1e-6);
  // The same measure between two windows, either way round.
  EXPECT_NEAR(window_distance_deg(window.data(), at_rest.data()), 10.0, 1e-6);
  EXPECT_NEAR(window_distance_deg(at_rest.data(), window.data()), 10.0, 1e-6);
  EXPECT_NEAR(window_distance_deg(window.data(), window.data()), 0.0, 1e-9);
}

TEST(GestureWindow, TheWeightIsDepartureTimesConsistencyEachInZeroToOne) {
  EXPECT_FLOAT_EQ(gesture_weight(10.0, 0.0), 0.5f);   // half the full departure, perfectly consistent
  EXPECT_FLOAT_EQ(gesture_weight(45.0, 0.0), 1.f);    // departure caps at 1
  EXPECT_FLOAT_EQ(gesture_weight(20.0, 15.0), 0.5f);  // its word's other windows lie 15° away: half
  EXPECT_FLOAT_EQ(gesture_weight(20.0, 40.0), 0.f);   // a word whose windows share nothing weighs nothing
}

TEST(GestureWindow, TheRestPoseIsEachCoordinatesMedianSoAFewGestureFramesDoNotMoveIt) {
  PoseSequence clip = PoseSequence::Zero(5, ted10::kPoseDims);
  for (int f = 0; f < 5; ++f) clip(f, 0) = f == 2 ? 9.f : float(f);
  EXPECT_FLOAT_EQ(clip_rest_pose(clip)(0), 3.f);  // of 0, 1, 9, 3, 4
}

TEST(GestureTrack, TheEntrysOwnOnsetLandsOnTheSpokenWordsOnset) {
  const std::vector<float> window = marked_window();
  const int onset = 20;
  const GestureTrack track = place_gestures({{window.data(), 1.f, onset}}, 0, 40, 1.f);
  // Window frame k = kGestureLeadFrames is the entry's own onset.
  for (int k = 0; k < kGestureWindowFrames; ++k)
    EXPECT_NEAR(raw_at(track, onset - kGestureLeadFrames + k, 4), 0.01f * float(k + 1), 1e-6) << k;
  EXPECT_NEAR(raw_at(track, onset, 0), 0.01f * float(kGestureLeadFrames + 1), 1e-6);
  // Tracks of a later window of the speech see the same frames shifted.
  const GestureTrack later = place_gestures({{window.data(), 1.f, onset}}, 15, 20, 1.f);
  EXPECT_NEAR(later.motion(onset - 15, 4), track.motion(onset, 4), 1e-6);
}

TEST(GestureTrack, ConfidenceFollowsTheTaperTimesWeightAndStrengthAndIsZeroOutsideTheWindow) {
  const std::vector<float> window = marked_window();
  const int onset = 20;
  const GestureTrack track = place_gestures({{window.data(), 0.8f, onset}}, 0, 40, 0.5f);
  for (int t = 0; t < 40; ++t) {
    const float expected = 0.8f * 0.5f * window_taper(t - onset + kGestureLeadFrames);
    EXPECT_FLOAT_EQ(track.confidence[size_t(t)], expected) << t;
    if (expected == 0.f)
      for (int d = 0; d < ted10::kPoseDims; ++d) EXPECT_EQ(track.motion(t, d), 0.f);
  }
  EXPECT_EQ(track.confidence[size_t(onset - kGestureLeadFrames - 1)], 0.f);
  EXPECT_EQ(track.confidence[size_t(onset + kGestureFollowFrames)], 0.f);
  // Strength 0 is no track at all.
  const GestureTrack none = place_gestures({{window.data(), 0.8f, onset}}, 0, 40, 0.f);
  for (float c : none.confidence) EXPECT_EQ(c, 0.f);
}

TEST(GestureTrack, OverlappingEntriesMixByConfidenceSoAStrongGestureOutweighsAWordAtRest) {
  const std::vector<float> a = marked_window(1.f), b = marked_window(3.f);
  const int onset = 20;
  const GestureTrack track = place_gestures({{a.data(), 0.9f, onset}, {b.data(), 0.1f, onset}}, 0, 40, 1.f);
  // At the onset both tapers are 1: (0.9 · a + 0.1 · b) / 1.0, and the confidence is the larger.
  const float va = 0.01f * float(kGestureLeadFrames + 1);
  EXPECT_NEAR(raw_at(track, onset, 7), 0.9f * va + 0.1f * 3.f * va, 1e-6);
  EXPECT_FLOAT_EQ(track.confidence[size_t(onset)], 0.9f);
}

TEST(GestureTrack, TheGeneratorReadsTheMotionTimesConfidenceThenTheConfidence) {
  const std::vector<float> window = marked_window();
  const GestureTrack track = place_gestures({{window.data(), 0.5f, 10}}, 0, 30, 1.f);
  std::vector<float> out(size_t(30 * kGestureTrackDims), -1.f);
  write_generator_track(track, out.data());
  for (int t = 0; t < 30; ++t) {
    EXPECT_EQ(out[size_t(t * kGestureTrackDims + 27)], track.confidence[size_t(t)]);
    EXPECT_FLOAT_EQ(out[size_t(t * kGestureTrackDims + 3)], track.motion(t, 3) * track.confidence[size_t(t)]);
  }
}

TEST(GestureRetrieval, AWordFindsItsMostSimilarEntriesOfOtherClipsOnly) {
  // Four unit keys along axes 0, 0, 1 and a mix; clips 0, 1, 1, 2.
  std::vector<float> keys(4 * kTextFeatureDims, 0.f);
  keys[0 * kTextFeatureDims + 0] = 1.f;
  keys[1 * kTextFeatureDims + 0] = 1.f;
  keys[2 * kTextFeatureDims + 1] = 1.f;
  keys[3 * kTextFeatureDims + 0] = 0.6f;
  keys[3 * kTextFeatureDims + 1] = 0.8f;
  const std::vector<int32_t> clips = {0, 1, 1, 2};
  const GestureKeys memory{keys.data(), clips.data(), 4};
  std::vector<float> query(kTextFeatureDims, 0.f);
  query[0] = 1.f;
  auto found = nearest_entries(memory, query.data(), 1, {}, 2);
  ASSERT_EQ(found[0].size(), 2u);
  EXPECT_EQ(found[0][0].entry, 0);  // a tie with entry 1: the lower index first
  EXPECT_EQ(found[0][1].entry, 1);
  EXPECT_FLOAT_EQ(found[0][0].similarity, 1.f);
  // Said in clip 1: its own clip's entries (1 and 2) are never found, however similar.
  found = nearest_entries(memory, query.data(), 1, {1}, 8);
  ASSERT_EQ(found[0].size(), 2u);
  EXPECT_EQ(found[0][0].entry, 0);
  EXPECT_EQ(found[0][1].entry, 3);
  EXPECT_NEAR(found[0][1].similarity, 0.6f, 1e-6);
  EXPECT_THROW(nearest_entries(memory, query.data(), 1, {1, 2}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace gesturegen
