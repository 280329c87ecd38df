// Alignment and recognition on real audio: speech the built-in voice makes (its own word times
// are the truth), speech of flite (a second synthesiser, one PocketSphinx's recogniser
// understands: it hears little of espeak-ng's voice), silence, scripts that do not match, and —
// in the optional tier — real speech against its MFA alignment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/audio/audio_io.h"
#include "core/audio/voice.h"
#include "core/common/child_process.h"
#include "core/common/input_error.h"
#include "core/speech/alignment_check.h"
#include "core/speech/speech_model.h"
#include "core/speech/transcription.h"
#include "core/text/plain_text_words.h"
#include "core/text/transcript_io.h"
#include "core/text/utf8_text.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

// espeak-ng speaks each of its words as one word event (no phrase folded into one, see voice.h),
// so the voice's transcript has exactly the script's words.
constexpr const char* kSentence =
    "The quick brown fox jumps over the lazy dog, and then it runs back home to sleep under a warm blanket.";

// Six sentences, 97 words, 31 s in the voice.
constexpr const char* kStory[] = {
    "Last summer we drove along the coast for three weeks.",
    "Every morning my sister checked the weather and planned the route, while I packed the car and made coffee.",
    "We stopped in small towns, ate fresh fish by the harbour and talked to people who had lived there all their lives.",
    "One evening a storm came in from the sea, and we waited it out in an old hotel with creaking floors.",
    "By the end of the trip we had seen eleven lighthouses, two whales and far too many souvenir shops.",
    "I would do it again tomorrow.",
};

std::string story(const std::vector<int>& sentences) {
  std::string text;
  for (const int s : sentences) text += (text.empty() ? "" : " ") + std::string(kStory[s]);
  return text;
}

std::vector<std::string> words_of(const Transcript& t) {
  std::vector<std::string> out;
  for (const TimedWord& w : t) out.push_back(w.word);
  return out;
}

// Sorted absolute differences of the starts (or ends) of `got` and `truth`, seconds.
std::vector<double> errors(const Transcript& got, const Transcript& truth, bool starts) {
  std::vector<double> out;
  for (size_t i = 0; i < std::min(got.size(), truth.size()); ++i)
    out.push_back(std::fabs(starts ? got[i].start_s - truth[i].start_s : got[i].end_s - truth[i].end_s));
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<double> boundary_errors(const Transcript& got, const Transcript& truth) {
  std::vector<double> out = errors(got, truth, true), ends = errors(got, truth, false);
  out.insert(out.end(), ends.begin(), ends.end());
  std::sort(out.begin(), out.end());
  return out;
}

double quantile(const std::vector<double>& sorted, double q) {
  return sorted.empty() ? 0.0 : sorted[std::min(sorted.size() - 1, size_t(q * double(sorted.size())))];
}

double share_within(const std::vector<double>& errors, double limit_s) {
  return double(std::count_if(errors.begin(), errors.end(), [&](double e) { return e <= limit_s + 1e-9; })) /
         double(errors.size());
}

// Word error rate of `heard` against `reference` (lower case, punctuation dropped), by edit distance.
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

// `text` spoken by flite's `voice` (16 kHz), through its command-line program (Debian's flite,
// installed by scripts/setup.sh).
std::vector<float> flite_speech(const std::string& text, const std::string& voice) {
  // One folder per text: tests run in parallel, and each call empties its folder.
  const std::filesystem::path wav =
      test::scratch_dir("flite-" + voice + "-" + std::to_string(std::hash<std::string>{}(text))) / "speech.wav";
  const ChildResult result = run_child_process({"flite", "-voice", voice, "-t", text, "-o", wav.string()});
  if (!result.succeeded()) throw std::runtime_error("flite " + result.describe());
  return load_audio(wav).samples;
}

// The script's problem, or "" when it was accepted.
std::string refusal(const std::vector<float>& samples, const std::string& script) {
  try {
    transcribe_speech(samples, plain_text_words(script), "script.txt");
    return "";
  } catch (const InputError& error) {
    EXPECT_EQ(error.source(), "script.txt");
    return error.problem();
  }
}

// The voice's word times mark where espeak-ng starts each word and where its sound stops before
// the next word (voice.h): a word's end therefore includes the closure and release of a final
// stop up to the next word, where the aligner puts a short silence. Measured here: starts within
// 61 ms, ends within 121 ms, median 15–20 ms. Tolerances: starts 100 ms, ends 200 ms, median
// 40 ms (the target for real speech).
TEST(Transcription, AlignsTheVoicesSpeechToItsOwnWordTimes) {
  const SpokenText spoken = speak(kSentence);
  ASSERT_EQ(words_of(spoken.transcript), plain_text_words(kSentence));
  const Transcription t = transcribe_speech(spoken.audio.samples, plain_text_words(kSentence));
  EXPECT_EQ(t.method, TranscriptionMethod::Aligned);
  ASSERT_EQ(words_of(t.words), words_of(spoken.transcript));
  const std::vector<double> all = boundary_errors(t.words, spoken.transcript);
  std::printf("voice alignment: median %.0f ms, worst start %.0f ms, worst end %.0f ms\n", 1000 * quantile(all, 0.5),
              1000 * errors(t.words, spoken.transcript, true).back(), 1000 * errors(t.words, spoken.transcript, false).back());
  EXPECT_LE(quantile(all, 0.5), 0.040);
  EXPECT_LE(errors(t.words, spoken.transcript, true).back(), 0.100);
  EXPECT_LE(errors(t.words, spoken.transcript, false).back(), 0.200);
  for (const AlignedWord& w : t.aligned) EXPECT_EQ(w.source, PronunciationSource::Dictionary) << w.timed.word;
  EXPECT_TRUE(t.check.matches());
}

TEST(Transcription, AWordNotInTheDictionaryIsPronouncedByRuleAndAligned) {
  const std::string sentence = "Please open gesturegen and press the big green button twice.";
  const SpokenText spoken = speak(sentence);
  const Transcription t = transcribe_speech(spoken.audio.samples, plain_text_words(sentence));
  ASSERT_EQ(words_of(t.words), words_of(spoken.transcript));
  ASSERT_EQ(t.aligned[2].timed.word, "gesturegen");
  EXPECT_EQ(t.aligned[2].source, PronunciationSource::LetterToSound);
  EXPECT_FALSE(t.aligned[2].phones.empty());
  EXPECT_NEAR(t.words[2].start_s, spoken.transcript[2].start_s, 0.100);
  EXPECT_NEAR(t.words[2].end_s, spoken.transcript[2].end_s, 0.200);
  bool reported = false;
  for (const std::string& line : t.summary()) reported |= line.find("gesturegen (") != std::string::npos;
  EXPECT_TRUE(reported) << "the summary names the word pronounced by rule";
}

TEST(Transcription, ALongScriptOfTheVoiceIsAcceptedAndTimedInOrder) {
  const std::string text = story({0, 1, 2, 3, 4, 5});
  const SpokenText spoken = speak(text);
  const Transcription t = transcribe_speech(spoken.audio.samples, plain_text_words(text));
  ASSERT_EQ(t.words.size(), plain_text_words(text).size());
  for (size_t i = 0; i < t.words.size(); ++i) {
    EXPECT_LT(t.words[i].start_s, t.words[i].end_s);
    if (i) EXPECT_LE(t.words[i - 1].end_s, t.words[i].start_s + 1e-9);
  }
  EXPECT_LE(t.words.back().end_s, spoken.audio.duration_s() + 1e-9);
  // The story's third sentence starts with "We stopped", word 29 of the script, where the voice
  // says it.
  ASSERT_EQ(t.words[29].word, "We");
  const auto said = std::find_if(spoken.transcript.begin(), spoken.transcript.end(),
                                 [](const TimedWord& w) { return w.word == "We"; });
  ASSERT_NE(said, spoken.transcript.end());
  EXPECT_NEAR(t.words[29].start_s, said->start_s, 0.100);
}

TEST(Transcription, AnotherVoicesScriptIsAcceptedToo) {
  // flite's speech fits PocketSphinx's model far better than espeak-ng's, as real speech does.
  const std::string text = story({0, 1, 2});
  const std::vector<float> samples = flite_speech(text, "awb");
  const Transcription t = transcribe_speech(samples, plain_text_words(text));
  EXPECT_EQ(t.words.size(), plain_text_words(text).size());
  EXPECT_TRUE(t.check.matches());
}

TEST(Transcription, RecognitionFindsMostWordsOfAClearSentence) {
  // Measured: flite's awb voice 10 % word error rate on this sentence (espeak-ng's voice 100 %).
  const std::vector<float> samples = flite_speech(kSentence, "awb");
  const Transcription t = transcribe_speech(samples, std::nullopt);
  EXPECT_EQ(t.method, TranscriptionMethod::Recognised);
  const double wer = word_error_rate(plain_text_words(kSentence), words_of(t.words));
  std::printf("flite recognition: WER %.0f %% (%zu words heard)\n", 100 * wer, t.words.size());
  EXPECT_LE(wer, 0.3);
  for (size_t i = 0; i < t.words.size(); ++i) {
    EXPECT_LT(t.words[i].start_s, t.words[i].end_s);
    if (i) EXPECT_GE(t.words[i].start_s, t.words[i - 1].end_s - 1e-9);
  }
  EXPECT_LE(t.words.back().end_s, double(samples.size()) / kModelSampleRate + 1e-9);
}

TEST(Transcription, AScriptOfAnotherRecordingIsReported) {
  const SpokenText spoken = speak(kSentence);
  const std::string problem = refusal(
      spoken.audio.samples,
      "Our committee met on a rainy Tuesday to discuss the budget for books, computers and teachers of the school.");
  EXPECT_NE(problem.find("does not match the audio"), std::string::npos) << problem;
}

TEST(Transcription, ASentenceAddedToTheScriptIsReported) {
  const SpokenText spoken = speak(story({0, 1, 2, 3, 4, 5}));
  const std::string problem =
      refusal(spoken.audio.samples, story({0, 1}) + " Then it started to rain. " + story({2, 3, 4, 5}));
  EXPECT_NE(problem.find("does not match the audio"), std::string::npos) << problem;
}

// The aligner fits a script that lacks a sentence (measured: it gives the sentence's speech to
// one long silence), so only the check finds it — for both voices.
TEST(Transcription, ASentenceMissingFromTheScriptIsReportedWhereItWasSaid) {
  const SpokenText spoken = speak(story({0, 1, 2, 3, 4, 5}));
  const std::string script = story({0, 1, 3, 4, 5});
  EXPECT_NE(refusal(spoken.audio.samples, script).find("speech that the script has no words for"), std::string::npos);

  SphinxDecoder decoder(default_speech_model());
  const ScriptAlignment alignment = align_script(decoder, spoken.audio.samples, plain_text_words(script));
  ASSERT_TRUE(alignment.complete);
  const AlignmentCheck check = check_alignment(decoder, spoken.audio.samples, alignment);
  ASSERT_EQ(check.unscripted_speech.size(), 1u);
  // The missing sentence is the voice's words 29 … 50 ("We" … "lives").
  const double said_from = spoken.transcript[29].start_s, said_to = spoken.transcript[50].end_s;
  ASSERT_EQ(spoken.transcript[50].word, "lives");
  const UnscriptedSpeech& found = check.unscripted_speech[0];
  std::printf("missing sentence said %.2f–%.2f s; reported %.2f–%.2f s (%.1f s of speech)\n", said_from, said_to,
              found.start_s, found.end_s, found.speech_s);
  EXPECT_LT(found.start_s, said_from + 1.0);
  EXPECT_GT(found.end_s, said_to - 1.0);
  EXPECT_EQ(found.words_before, 29u);
}

TEST(Transcription, ASentenceMissingFromTheScriptOfAnotherVoiceIsReported) {
  const std::vector<float> samples = flite_speech(story({0, 1, 2, 3}), "awb");
  EXPECT_NE(refusal(samples, story({0, 2, 3})).find("does not match the audio"), std::string::npos);
}

TEST(Transcription, EmptyAudioIsRefused) {
  EXPECT_THROW(transcribe_speech({}, std::nullopt), InputError);
}

TEST(Transcription, SilenceHasNoWordsAndNoScriptFitsIt) {
  const std::vector<float> silence(2 * kModelSampleRate, 0.f);
  const Transcription t = transcribe_speech(silence, std::nullopt);
  EXPECT_TRUE(t.words.empty());
  EXPECT_NE(refusal(silence, "hello there my friend").find("does not match the audio"), std::string::npos);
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
  EXPECT_EQ(a.check.worst_excess_nats, b.check.worst_excess_nats);
  const Transcription c = transcribe_speech(spoken.audio.samples, std::nullopt);
  const Transcription d = transcribe_speech(spoken.audio.samples, std::nullopt);
  EXPECT_EQ(words_of(c.words), words_of(d.words));
}

// Optional tier: real conversational speech (BEAT) against its Montreal Forced Aligner
// TextGrid. The TextGrid's own words, as plain text, are aligned; every word start and end is
// compared with MFA's. Targets (issue #16): median ≤ 40 ms, ≥ 85 % within 100 ms.
TEST(Transcription, RealSpeechAlignsLikeMfa) {
  const auto shared = test::shared_data_dir();
  if (!shared || !std::filesystem::exists(*shared / "speech")) GTEST_SKIP() << "no shared speech samples";
  int recordings = 0;
  for (const auto& entry : std::filesystem::directory_iterator(*shared / "speech")) {
    if (entry.path().extension() != ".wav") continue;
    const std::filesystem::path grid = std::filesystem::path(entry.path()).replace_extension(".TextGrid");
    if (!std::filesystem::exists(grid)) continue;
    ++recordings;
    const Transcript mfa = read_transcript(grid).words;
    const MonoAudio audio = load_audio(entry.path());
    const Transcription aligned = transcribe_speech(audio.samples, words_of(mfa), grid.string());
    ASSERT_EQ(words_of(aligned.words), words_of(mfa));
    const std::vector<double> e = boundary_errors(aligned.words, mfa);
    const Transcription heard = transcribe_speech(audio.samples, std::nullopt);
    const double wer = word_error_rate(words_of(mfa), words_of(heard.words));
    std::printf("%s: %zu words, %zu boundaries: median %.0f ms, p90 %.0f ms, within 50 ms %.1f %%, within 100 ms "
                "%.1f %%; recognition WER %.1f %%\n",
                entry.path().filename().c_str(), mfa.size(), e.size(), 1000 * quantile(e, 0.5), 1000 * quantile(e, 0.9),
                100 * share_within(e, 0.05), 100 * share_within(e, 0.1), 100 * wer);
    EXPECT_LE(quantile(e, 0.5), 0.040);
    EXPECT_GE(share_within(e, 0.100), 0.85);
  }
  EXPECT_GT(recordings, 0);
}

// Optional tier: the same real speech with scripts that do not match it, each of which the
// aligner's search can still fit (measured), so the check must catch them.
TEST(Transcription, RealSpeechWithAWrongScriptIsReported) {
  const auto shared = test::shared_data_dir();
  if (!shared || !std::filesystem::exists(*shared / "speech")) GTEST_SKIP() << "no shared speech samples";
  for (const auto& entry : std::filesystem::directory_iterator(*shared / "speech")) {
    if (entry.path().extension() != ".wav") continue;
    const std::filesystem::path grid = std::filesystem::path(entry.path()).replace_extension(".TextGrid");
    if (!std::filesystem::exists(grid)) continue;
    const std::vector<std::string> words = words_of(read_transcript(grid).words);
    if (words.size() < 100) continue;
    const std::vector<float> samples = load_audio(entry.path()).samples;
    const auto without = [&](size_t first, size_t end) {
      std::vector<std::string> script(words.begin(), words.begin() + std::ptrdiff_t(first));
      script.insert(script.end(), words.begin() + std::ptrdiff_t(end), words.end());
      return script;
    };
    std::vector<std::string> inserted = words;
    const std::vector<std::string> phrase{"then", "it", "started", "to", "rain"};
    inserted.insert(inserted.begin() + std::ptrdiff_t(words.size() * 3 / 5), phrase.begin(), phrase.end());
    const size_t middle = words.size() / 2;
    const std::vector<std::pair<std::string, std::vector<std::string>>> scripts{
        {"the first 15 words missing", without(0, 15)},
        {"11 words missing in the middle", without(middle, middle + 11)},
        {"50 words missing in the middle", without(middle - 25, middle + 25)},
        {"the last 15 words missing", without(words.size() - 15, words.size())},
        {"5 words inserted", inserted},
    };
    for (const auto& [what, script] : scripts) {
      try {
        transcribe_speech(samples, script, "script");
        ADD_FAILURE() << entry.path().filename() << " with " << what << " was accepted";
      } catch (const InputError& error) {
        std::printf("%s with %s: %s\n", entry.path().filename().c_str(), what.c_str(), error.problem().c_str());
      }
    }
  }
}

}  // namespace
}  // namespace gesturegen
