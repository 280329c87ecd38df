// Where recognition cuts a long recording: in the middle of the longest pause 10–30 s into each
// piece (speech frames made by hand, 100 per second).
#include <gtest/gtest.h>

#include "core/speech/speech_recognition.h"

namespace gesturegen {
namespace {

// `seconds` of speech with pauses [from, to) seconds.
std::vector<bool> speech_with_pauses(double seconds, const std::vector<std::pair<double, double>>& pauses) {
  std::vector<bool> speech(size_t(seconds * 100), true);
  for (const auto& [from, to] : pauses)
    for (size_t t = size_t(from * 100); t < size_t(to * 100); ++t) speech[t] = false;
  return speech;
}

TEST(RecognitionCuts, ARecordingOfAtMostAPieceIsNotCut) {
  EXPECT_TRUE(recognition_cuts(speech_with_pauses(30.0, {{12, 13}})).empty());
  EXPECT_TRUE(recognition_cuts({}).empty());
}

TEST(RecognitionCuts, CutsInTheMiddleOfTheLongestPauseInRange) {
  // Pauses: 5 s (too early for the first piece), 14 s (short), 22 s (longest in 10–30 s),
  // 45 s (the longest of the second piece's range 32–52 s), 60 s.
  const std::vector<bool> speech =
      speech_with_pauses(70.0, {{5.0, 6.5}, {14.0, 14.3}, {22.0, 22.8}, {45.0, 45.6}, {50.0, 50.2}, {60.0, 60.4}});
  const std::vector<size_t> cuts = recognition_cuts(speech);
  ASSERT_EQ(cuts.size(), 2u);
  EXPECT_EQ(cuts[0], 2240u);  // the middle of 22.0–22.8 s
  EXPECT_EQ(cuts[1], 4530u);  // the middle of 45.0–45.6 s; 24.7 s remain
}

TEST(RecognitionCuts, SpeechWithoutPausesIsCutEvery20Seconds) {
  const std::vector<size_t> cuts = recognition_cuts(speech_with_pauses(65.0, {}));
  EXPECT_EQ(cuts, (std::vector<size_t>{2000, 4000}));
}

}  // namespace
}  // namespace gesturegen
