// Alignment and recognition on real audio: speech the built-in voice makes (its own word times
// are the truth), silence, a wrong script, and — in the optional tier — real speech against
// its MFA alignment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/audio/audio_io.h"
#include "core/audio/voice.h"
#include "core/common/input_error.h"
#include "core/speech/transcription.h"
#include "core/text/plain_text_words.h"
#include "core/text/transcript_io.h"
#include "core/text/utf8_text.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

constexpr const char* kSentence =
    "The quick brown fox jumps over the lazy dog, and then it runs back home to sleep in the warm sun.";

std::vector<std::string> words_of(const Transcript& t) {
  std::vector<std::string> out;
  for (const TimedWord& w : t) out.push_back(w.word);
  return out;
}

// Every start and end of `got` against `truth` (the same words in the same order), seconds.
std::vector<double> boundary_errors(const Transcript& got, const Transcript& truth) {
  std::vector<double> errors;
  for (size_t i = 0; i < std::min(got.size(), truth.size()); ++i) {
    errors.push_back(std::fabs(got[i].start_s - truth[i].start_s));
    errors.push_back(std::fabs(got[i].end_s - truth[i].end_s));
  }
  std::sort(errors.begin(), errors.end());
  return errors;
}

double quantile(const std::vector<double>& sorted, double q) {
  return sorted.empty() ? 0.0 : sorted[std::min(sorted.size() - 1, size_t(q * double(sorted.size())))];
}

double share_within(const std::vector<double>& errors, double limit_s) {
  return double(std::count_if(errors.begin(), errors.end(), [&](double e) { return e <= limit_s + 1e-9; })) /
         double(errors.size());
}

// Word error rate of `heard` against `reference` (lower case), by edit distance.
double word_error_rate(const std::vector<std::string>& reference, const std::vector<std::string>& heard) {
  std::vector<size_t> previous(heard.size() + 1), current(heard.size() + 1);
  for (size_t j = 0; j <= heard.size(); ++j) previous[j] = j;
  for (size_t i = 1; i <= reference.size(); ++i) {
    current[0] = i;
    for (size_t j = 1; j <= heard.size(); ++j)
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1,
                             previous[j - 1] + (lower_case(reference[i - 1]) == lower_case(heard[j - 1]) ? 0 : 1)});
    std::swap(previous, current);
  }
  return double(previous[heard.size()]) / double(reference.size());
}

// The voice's word times mark where espeak-ng starts each word and where its sound stops
// (voice.h): a word's first consonant may be quiet and a pause may hold breath noise, so they
// are the truth to within a phone, not to the sample. Measured here: median 10-20 ms, the worst
// boundary about 80 ms. Tolerance: every boundary within 150 ms (half a short word), median
// within 40 ms (the target for real speech).
TEST(Transcription, AlignsTheVoicesSpeechToItsOwnWordTimes) {
  const SpokenText spoken = speak(kSentence);
  const Transcription t = transcribe_speech(spoken.audio.samples, plain_text_words(kSentence));
  EXPECT_EQ(t.method, TranscriptionMethod::Aligned);
  ASSERT_EQ(words_of(t.words), words_of(spoken.transcript));
  const std::vector<double> errors = boundary_errors(t.words, spoken.transcript);
  std::printf("voice alignment: median %.0f ms, worst %.0f ms\n", 1000 * quantile(errors, 0.5), 1000 * errors.back());
  EXPECT_LE(quantile(errors, 0.5), 0.040);
  EXPECT_LE(errors.back(), 0.150);
  for (const AlignedWord& w : t.aligned) EXPECT_EQ(w.source, PronunciationSource::Dictionary) << w.timed.word;
}

TEST(Transcription, AWordNotInTheDictionaryIsPronouncedByRuleAndAligned) {
  const std::string sentence = "Please open gesturegen and press the big green button twice.";
  const SpokenText spoken = speak(sentence);
  const Transcription t = transcribe_speech(spoken.audio.samples, plain_text_words(sentence));
  ASSERT_EQ(words_of(t.words), words_of(spoken.transcript));
  ASSERT_EQ(t.aligned[2].timed.word, "gesturegen");
  EXPECT_EQ(t.aligned[2].source, PronunciationSource::LetterToSound);
  EXPECT_FALSE(t.aligned[2].phones.empty());
  EXPECT_NEAR(t.words[2].start_s, spoken.transcript[2].start_s, 0.150);
  EXPECT_NEAR(t.words[2].end_s, spoken.transcript[2].end_s, 0.150);
  bool reported = false;
  for (const std::string& line : t.summary()) reported |= line.find("gesturegen (") != std::string::npos;
  EXPECT_TRUE(reported) << "the summary names the word pronounced by rule";
}

TEST(Transcription, RecognitionFindsMostWordsOfAClearSentence) {
  const SpokenText spoken = speak(kSentence);
  const Transcription t = transcribe_speech(spoken.audio.samples, std::nullopt);
  EXPECT_EQ(t.method, TranscriptionMethod::Recognised);
  const double wer = word_error_rate(words_of(spoken.transcript), words_of(t.words));
  std::printf("voice recognition: WER %.0f %% (%zu words heard)\n", 100 * wer, t.words.size());
  EXPECT_LE(wer, 0.5);
  for (size_t i = 1; i < t.words.size(); ++i) EXPECT_GE(t.words[i].start_s, t.words[i - 1].end_s - 1e-9);
}

TEST(Transcription, AScriptOfAnotherRecordingIsReported) {
  const SpokenText spoken = speak(kSentence);
  const std::string other =
      "Our committee met on a rainy Tuesday to discuss the budget for books, computers and teachers of the school.";
  try {
    transcribe_speech(spoken.audio.samples, plain_text_words(other), "other.txt");
    FAIL() << "a script of other words was forced onto the speech";
  } catch (const InputError& error) {
    EXPECT_EQ(error.source(), "other.txt");
    EXPECT_NE(error.problem().find("does not match the audio"), std::string::npos) << error.what();
  }
}

TEST(Transcription, EmptyAudioIsRefused) {
  EXPECT_THROW(transcribe_speech({}, std::nullopt), InputError);
}

TEST(Transcription, SilenceHasNoWordsAndNoScriptFitsIt) {
  const std::vector<float> silence(2 * kModelSampleRate, 0.f);
  const Transcription t = transcribe_speech(silence, std::nullopt);
  EXPECT_TRUE(t.words.empty());
  EXPECT_THROW(transcribe_speech(silence, plain_text_words("hello there my friend")), InputError);
}

TEST(Transcription, TheSameInputGivesTheSameTimes) {
  const SpokenText spoken = speak(kSentence);
  const Transcription a = transcribe_speech(spoken.audio.samples, plain_text_words(kSentence));
  const Transcription b = transcribe_speech(spoken.audio.samples, plain_text_words(kSentence));
  ASSERT_EQ(a.words.size(), b.words.size());
  for (size_t i = 0; i < a.words.size(); ++i) {
    EXPECT_EQ(a.words[i].start_s, b.words[i].start_s);
    EXPECT_EQ(a.words[i].end_s, b.words[i].end_s);
  }
}

// Optional tier: real conversational speech (BEAT) against its Montreal Forced Aligner
// TextGrid. The TextGrid's own words, as plain text, are aligned; every word start and end is
// compared with MFA's. Targets (issue #16): median ≤ 40 ms, ≥ 85 % within 100 ms.
TEST(Transcription, RealSpeechAlignsLikeMfa) {
  const auto shared = test::shared_data_dir();
  if (!shared || !std::filesystem::exists(*shared / "speech")) GTEST_SKIP() << "no shared speech samples";
  for (const auto& entry : std::filesystem::directory_iterator(*shared / "speech")) {
    if (entry.path().extension() != ".wav") continue;
    const std::filesystem::path grid = std::filesystem::path(entry.path()).replace_extension(".TextGrid");
    if (!std::filesystem::exists(grid)) continue;
    const Transcript mfa = read_transcript(grid).words;
    const MonoAudio audio = load_audio(entry.path());
    const Transcription aligned = transcribe_speech(audio.samples, words_of(mfa), grid.string());
    ASSERT_EQ(words_of(aligned.words), words_of(mfa));
    const std::vector<double> errors = boundary_errors(aligned.words, mfa);
    const Transcription heard = transcribe_speech(audio.samples, std::nullopt);
    const double wer = word_error_rate(words_of(mfa), words_of(heard.words));
    std::printf("%s: %zu words, %zu boundaries: median %.0f ms, p90 %.0f ms, within 50 ms %.1f %%, within 100 ms "
                "%.1f %%; recognition WER %.1f %%\n",
                entry.path().filename().c_str(), mfa.size(), errors.size(), 1000 * quantile(errors, 0.5),
                1000 * quantile(errors, 0.9), 100 * share_within(errors, 0.05), 100 * share_within(errors, 0.1),
                100 * wer);
    EXPECT_LE(quantile(errors, 0.5), 0.040);
    EXPECT_GE(share_within(errors, 0.100), 0.85);
  }
}

}  // namespace
}  // namespace gesturegen
