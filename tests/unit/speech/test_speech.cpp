// The Speech value (core/speech/speech.h): the one request check, and speech read from a file,
// from samples in memory and from the voice, each compared with what the lower layers give for
// the same input on their own.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/audio/audio_io.h"
#include "core/audio/voice.h"
#include "core/common/input_error.h"
#include "core/speech/speech.h"
#include "core/text/plain_text_words.h"
#include "core/text/transcript_io.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

constexpr const char* kSentence = "We point over there, and then we come back home to sit by a warm fire.";

void expect_refused(const SpeechRequest& request, const std::string& field, const std::string& wording) {
  try {
    check_speech_request(request);
    FAIL() << "accepted a request that should be refused (" << wording << ")";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "speech");
    EXPECT_EQ(e.field(), field);
    EXPECT_NE(e.problem().find(wording), std::string::npos) << e.what();
  }
}

TEST(SpeechRequestCheck, RefusesNoSoundTwoSoundsAndWordsThatHaveNoAudio) {
  expect_refused(SpeechRequest{}, "audio/text", "nothing to generate from");
  SpeechRequest both;
  both.audio_file = "talk.wav";
  both.text = "hello";
  expect_refused(both, "audio/text", "not both");
  SpeechRequest samples_and_file;
  samples_and_file.audio_file = "talk.wav";
  samples_and_file.audio_samples = MonoAudio{{0.1f}, 8000};
  expect_refused(samples_and_file, "audio/text", "not both");
  SpeechRequest words_for_the_voice;
  words_for_the_voice.text = "hello";
  words_for_the_voice.script = "hello";
  expect_refused(words_for_the_voice, "transcript", "the voice times its own words");
  SpeechRequest two_kinds_of_words;
  two_kinds_of_words.audio_file = "talk.wav";
  two_kinds_of_words.transcript = "talk.json";
  two_kinds_of_words.script = "hello";
  expect_refused(two_kinds_of_words, "transcript", "not several");
  SpeechRequest fine;
  fine.audio_file = "talk.wav";
  fine.script = "hello";
  EXPECT_NO_THROW(check_speech_request(fine));
}

TEST(Speech, FromAFileWithATimedTranscriptIsTheFileDecodedAndTheTranscriptAsWritten) {
  const auto dir = test::scratch_dir("speech-file");
  const SpokenText spoken = speak(kSentence);
  MonoAudio at_22k = resample(spoken.audio, 22050);  // a file at another rate, as users have
  write_wav(dir / "talk.wav", at_22k);
  write_transcript_json(dir / "talk.json", spoken.transcript);

  SpeechRequest request;
  request.audio_file = dir / "talk.wav";
  request.transcript = dir / "talk.json";
  const Speech speech = read_speech(request);
  EXPECT_EQ(speech.audio.samples, load_audio(dir / "talk.wav").samples);
  EXPECT_EQ(speech.audio.sample_rate, kModelSampleRate);
  EXPECT_EQ(speech.words_from, WordsSource::Transcript);
  ASSERT_EQ(speech.words.size(), spoken.transcript.size());
  for (size_t i = 0; i < speech.words.size(); ++i) EXPECT_EQ(speech.words[i].word, spoken.transcript[i].word);
  ASSERT_TRUE(speech.audio_file);
  EXPECT_EQ(*speech.audio_file, dir / "talk.wav");
  EXPECT_FALSE(speech.transcription);
  EXPECT_EQ(speech.inputs["audio"], (dir / "talk.wav").string());
  EXPECT_EQ(speech.inputs["transcript_timed"], true);
  EXPECT_EQ(speech.inputs["words"], "transcript");
}

TEST(Speech, ABadTranscriptIsReportedBeforeTheAudioIsRead) {
  const auto dir = test::scratch_dir("speech-bad-transcript");
  std::ofstream(dir / "talk.json") << "[{\"word\": \"hi\", \"start\": 0.5}]";
  SpeechRequest request;
  request.audio_file = dir / "missing.wav";  // never opened: the transcript is read first
  request.transcript = dir / "talk.json";
  try {
    read_speech(request);
    FAIL() << "read a transcript without an end";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), (dir / "talk.json").string()) << e.what();
  }
}

TEST(Speech, SamplesInMemoryAreResampledAsAFileWouldBeAndTheirWordsChecked) {
  const SpokenText spoken = speak(kSentence);
  const MonoAudio at_44k = resample(spoken.audio, 44100);
  SpeechRequest request;
  request.audio_samples = at_44k;
  request.words = spoken.transcript;
  const Speech speech = read_speech(request);
  EXPECT_EQ(speech.audio.samples, resample(at_44k, kModelSampleRate).samples);
  EXPECT_EQ(speech.audio.samples.size(), size_t(std::lround(at_44k.samples.size() * 16000.0 / 44100.0)));
  EXPECT_EQ(speech.words_from, WordsSource::Given);
  EXPECT_FALSE(speech.audio_file);
  EXPECT_EQ(speech.inputs["audio"], "samples");

  // Words that end after the audio are refused, naming them.
  SpeechRequest late = request;
  late.words->back().end_s = at_44k.duration_s() + 1.0;
  try {
    read_speech(late);
    FAIL() << "accepted words past the end of the audio";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "words");
    EXPECT_EQ(e.field().rfind("[" + std::to_string(spoken.transcript.size() - 1) + "]", 0), 0u) << e.what();
  }
  SpeechRequest empty;
  empty.audio_samples = MonoAudio{{}, 44100};
  EXPECT_THROW(read_speech(empty), InputError);
  SpeechRequest not_finite;
  not_finite.audio_samples = MonoAudio{{0.0f, NAN, 0.0f}, 44100};
  try {
    read_speech(not_finite);
    FAIL() << "accepted NaN samples";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "samples[1]");
  }
}

TEST(Speech, ATextIsTheVoicesAudioAndWords) {
  SpeechRequest request;
  request.text = kSentence;
  const Speech speech = read_speech(request);
  const SpokenText spoken = speak(kSentence);
  EXPECT_EQ(speech.audio.samples, spoken.audio.samples);
  ASSERT_EQ(speech.words.size(), spoken.transcript.size());
  for (size_t i = 0; i < speech.words.size(); ++i) {
    EXPECT_EQ(speech.words[i].word, spoken.transcript[i].word);
    EXPECT_EQ(speech.words[i].start_s, spoken.transcript[i].start_s);
  }
  EXPECT_EQ(speech.words_from, WordsSource::Voice);
  EXPECT_FALSE(speech.audio_file);
  EXPECT_EQ(speech.inputs["text"], kSentence);
}

TEST(Speech, AScriptIsAlignedAndWithoutTranscribingGivesNoWords) {
  const SpokenText spoken = speak(kSentence);
  SpeechRequest request;
  request.audio_samples = spoken.audio;
  request.script = kSentence;
  const Speech aligned = read_speech(request);
  EXPECT_EQ(aligned.words_from, WordsSource::Aligned);
  ASSERT_TRUE(aligned.transcription);
  const std::vector<std::string> script = plain_text_words(kSentence);
  ASSERT_EQ(aligned.words.size(), script.size());
  for (size_t i = 0; i < script.size(); ++i) {
    EXPECT_EQ(aligned.words[i].word, script[i]);
    // The voice's own word times are the truth: every aligned word starts within 0.25 s of it.
    EXPECT_NEAR(aligned.words[i].start_s, spoken.transcript[i].start_s, 0.25) << script[i];
  }
  EXPECT_EQ(aligned.inputs["words"], "aligned");

  request.transcribe = false;
  const Speech without = read_speech(request);
  EXPECT_EQ(without.words_from, WordsSource::None);
  EXPECT_TRUE(without.words.empty());
  EXPECT_FALSE(without.transcription);
  EXPECT_EQ(without.inputs["words"], "none");
}

}  // namespace
}  // namespace gesturegen
