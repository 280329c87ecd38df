// The espeak-ng voice: words come back in order with increasing, in-range times; the output is
// deterministic (the same call twice, or from two threads at once, gives the same samples);
// bad settings and empty text are InputErrors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "core/audio/voice.h"
#include "core/common/input_error.h"

namespace gesturegen {
namespace {

const std::string kPangram = "the quick brown fox jumps over the lazy dog";

TEST(Voice, PangramGivesNineWordsInOrderWithIncreasingInRangeTimes) {
  const SpokenText spoken = speak(kPangram);
  EXPECT_EQ(spoken.audio.sample_rate, 16000);
  const double duration = spoken.audio.duration_s();
  EXPECT_GT(duration, 1.5);  // nine words at 160 wpm ≈ 3.4 s; espeak-ng is a little quicker
  EXPECT_LT(duration, 6.0);

  const std::vector<std::string> expected = {"the", "quick", "brown", "fox", "jumps", "over", "the", "lazy", "dog"};
  ASSERT_EQ(spoken.transcript.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const TimedWord& w = spoken.transcript[i];
    EXPECT_EQ(w.word, expected[i]);
    EXPECT_GE(w.start_s, 0.0) << w.word;
    EXPECT_LT(w.start_s, w.end_s) << w.word;
    EXPECT_LE(w.end_s, duration) << w.word;
    if (i > 0) {
      EXPECT_GT(w.start_s, spoken.transcript[i - 1].start_s) << w.word;
      EXPECT_LE(spoken.transcript[i - 1].end_s, w.start_s) << w.word;  // words do not overlap
    }
  }
  // Audio is speech, not silence, and in range.
  double peak = 0;
  for (float v : spoken.audio.samples) peak = std::max(peak, double(std::fabs(v)));
  EXPECT_GT(peak, 0.05);
  EXPECT_LE(peak, 1.05);
}

TEST(Voice, SameTextTwiceGivesIdenticalSamplesAndTimes) {
  const SpokenText a = speak(kPangram);
  const SpokenText b = speak(kPangram);
  EXPECT_EQ(a.audio.samples, b.audio.samples);
  ASSERT_EQ(a.transcript.size(), b.transcript.size());
  for (size_t i = 0; i < a.transcript.size(); ++i) {
    EXPECT_EQ(a.transcript[i].start_s, b.transcript[i].start_s);
    EXPECT_EQ(a.transcript[i].end_s, b.transcript[i].end_s);
  }
}

TEST(Voice, ConcurrentCallsGiveTheSameAudioAsOneCall) {
  const SpokenText alone = speak("one two three");
  std::vector<SpokenText> results(3);
  std::vector<std::thread> threads;
  for (auto& result : results) threads.emplace_back([&result] { result = speak("one two three"); });
  for (auto& t : threads) t.join();
  for (const auto& result : results) EXPECT_EQ(result.audio.samples, alone.audio.samples);
}

TEST(Voice, APausedCommaBelongsToNoWord) {
  // The comma's pause lies between "Hello"'s end and "world"'s start.
  const SpokenText spoken = speak("Hello, world.");
  ASSERT_EQ(spoken.transcript.size(), 2u);
  EXPECT_EQ(spoken.transcript[0].word, "Hello");
  EXPECT_EQ(spoken.transcript[1].word, "world");
  EXPECT_LT(spoken.transcript[0].end_s + 0.05, spoken.transcript[1].start_s);
}

TEST(Voice, ANumberSpokenAsSeveralWordsStaysOneWrittenWord) {
  const SpokenText spoken = speak("I have 123 apples");
  std::vector<std::string> words;
  for (const auto& w : spoken.transcript) words.push_back(w.word);
  EXPECT_EQ(words, (std::vector<std::string>{"I", "have", "123", "apples"}));
  // "one hundred and twenty-three" takes longer than "have".
  EXPECT_GT(spoken.transcript[2].end_s - spoken.transcript[2].start_s,
            spoken.transcript[1].end_s - spoken.transcript[1].start_s);
}

TEST(Voice, NonAsciiWordsAreCutAtCharacterNotByteBoundaries) {
  // espeak-ng counts text positions in code points; a byte-based cut would split "é".
  const SpokenText spoken = speak("the café was naïve, über façade");
  std::vector<std::string> words;
  for (const auto& w : spoken.transcript) words.push_back(w.word);
  EXPECT_EQ(words, (std::vector<std::string>{"the", "café", "was", "naïve", "über", "façade"}));
}

TEST(Voice, FasterRateGivesShorterAudio) {
  const double slow = speak(kPangram, {"en-us", 120, 50}).audio.duration_s();
  const double fast = speak(kPangram, {"en-us", 300, 50}).audio.duration_s();
  EXPECT_LT(fast, slow * 0.7);
}

TEST(Voice, EmptyOrBlankTextIsAnInputError) {
  EXPECT_THROW(speak(""), InputError);
  EXPECT_THROW(speak(" \n\t "), InputError);
}

TEST(Voice, UnknownVoiceIsAnInputErrorNamingIt) {
  try {
    speak("hello", {"no-such-voice", 160, 50});
    FAIL() << "unknown voice accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-voice"), std::string::npos) << e.what();
  }
}

TEST(Voice, RateAndPitchOutsideEspeaksRangeAreInputErrors) {
  EXPECT_THROW(speak("hello", {"en-us", 20, 50}), InputError);
  EXPECT_THROW(speak("hello", {"en-us", 1000, 50}), InputError);
  EXPECT_THROW(speak("hello", {"en-us", 160, -1}), InputError);
  EXPECT_THROW(speak("hello", {"en-us", 160, 101}), InputError);
}

TEST(Voice, VariantVoicesWork) {
  const SpokenText spoken = speak("hello there", {"en-us+f3", 160, 50});
  EXPECT_EQ(spoken.transcript.size(), 2u);
  EXPECT_NE(spoken.audio.samples, speak("hello there").audio.samples);
}

}  // namespace
}  // namespace gesturegen
