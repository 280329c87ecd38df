// words_per_frame against frames worked out by hand, and against a direct reading of its rule.
#include <gtest/gtest.h>

#include <cmath>

#include <random>

#include "core/common/input_error.h"
#include "core/text/frame_alignment.h"

namespace gesturegen {
namespace {

const std::string P = kPadToken;

TEST(WordsPerFrame, MatchesHandComputedFramesAt15Fps) {
  // Frame times at 15 fps: 0, .067, .133, .2, .267, .333, .4, .467, .533, .6, .667, .733, .8
  // "so" [0, 0.2): frames 0–2; "when" [0.2, 0.5): starts exactly on frame 3 (0.2 s) and owns
  // it; frames 3–7; silence (0.5, 0.6): frame 8; "i" [0.6, 0.7): frame 9 (exactly 0.6 s) and
  // 10 (0.667 s); frames 11–13 are past every word.
  const Transcript words = {{"so", 0.0, 0.2}, {"when", 0.2, 0.5}, {"i", 0.6, 0.7}};
  const std::vector<std::string> expected = {"so", "so", "so", "when", "when", "when", "when",
                                             "when", P, "i", "i", P, P, P};
  EXPECT_EQ(words_per_frame(words, 14, 15.0), expected);
}

TEST(WordsPerFrame, AWordEndingExactlyOnAFrameTimeDoesNotCoverThatFrame) {
  // [start, end): "a" ends at 4/15 s, frame 4's time, so frame 4 is silent.
  const Transcript words = {{"a", 1.0 / 15.0, 4.0 / 15.0}};
  const std::vector<std::string> expected = {P, "a", "a", "a", P, P};
  EXPECT_EQ(words_per_frame(words, 6, 15.0), expected);
}

TEST(WordsPerFrame, ABoundaryRoundedAHairLateStillGoesToTheWordStartingThere) {
  const Transcript words = {{"a", 0.0, 0.2000000001}, {"b", 0.2000000001, 0.3}};
  const std::vector<std::string> expected = {"a", "a", "a", "b", "b", P};
  EXPECT_EQ(words_per_frame(words, 6, 15.0), expected);
}

TEST(WordsPerFrame, OtherFrameRatesShortWordsAndOverlaps) {
  // At 30 fps frames are 1/30 s apart; "x" [0.01, 0.03) covers no frame time; "y" [0.05, 0.2)
  // covers frames 2–5; "z" overlaps "y" from 0.1 and, being later, wins frames 3–5.
  const Transcript words = {{"x", 0.01, 0.03}, {"y", 0.05, 0.2}, {"z", 0.1, 0.2}};
  const std::vector<std::string> expected = {P, P, "y", "z", "z", "z", P, P};
  EXPECT_EQ(words_per_frame(words, 8, 30.0), expected);
}

TEST(WordsPerFrame, AgreesWithTheRuleAppliedFrameByFrameOnALongTranscript) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> gap(0.0, 0.3), length(0.0, 0.6);
  Transcript words;
  double t = 0;
  for (int i = 0; i < 400; ++i) {
    const double start = t + gap(random);
    t = start + length(random);
    words.push_back({"w" + std::to_string(i), start, t});
  }
  const int frames = static_cast<int>(t * 15) + 10;
  const std::vector<std::string> aligned = words_per_frame(words, frames, 15.0);
  ASSERT_EQ(aligned.size(), static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    std::string expected = P;
    for (const TimedWord& w : words)  // the header's rule; words do not overlap here
      if (w.start_s <= f / 15.0 + kFrameTimeSlack_s && f / 15.0 + kFrameTimeSlack_s < w.end_s) expected = w.word;
    ASSERT_EQ(aligned[static_cast<size_t>(f)], expected) << "frame " << f;
  }
}

TEST(WordsPerFrame, EmptyTranscriptAndZeroFramesAndBadArguments) {
  EXPECT_EQ(words_per_frame({}, 3), std::vector<std::string>(3, P));
  EXPECT_TRUE(words_per_frame({{"a", 0, 1}}, 0).empty());
  EXPECT_THROW(words_per_frame({}, -1), InputError);
  EXPECT_THROW(words_per_frame({}, 3, 0.0), InputError);
  EXPECT_THROW(words_per_frame({}, 3, NAN), InputError);
  EXPECT_THROW(words_per_frame({{"a", NAN, 1}}, 3), InputError);
}

}  // namespace
}  // namespace gesturegen
