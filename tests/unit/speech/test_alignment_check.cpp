// The alignment check on segments made by hand (no audio, no decoder): speech left to silence
// and words that fit the sound worse than the rest of the recording.
#include <gtest/gtest.h>

#include <cmath>

#include "core/speech/alignment_check.h"

namespace gesturegen {
namespace {

// Score units for `nats` per frame over `frames` frames.
int units(double nats_per_frame, int frames) { return int(std::lround(nats_per_frame * frames / kNatsPerScoreUnit)); }

DecodedSegment segment(const std::string& word, int first, int end, double nats_per_frame, bool filler = false) {
  DecodedSegment s;
  s.word = word;
  s.first_frame = first;
  s.end_frame = end;
  s.filler = filler;
  s.acoustic_score = units(nats_per_frame, end - first);
  return s;
}

// 10 s: twenty words of 0.4 s, each followed by 0.1 s of silence, every frame scored
// `word_nats` (words) or −2 (silence), and a phone loop over the same frames one nat per frame
// better everywhere.
struct Recording {
  std::vector<DecodedSegment> path, phones;
  std::vector<bool> speech = std::vector<bool>(1000, false);
  Transcript words;
};

Recording twenty_words(double word_nats = -20) {
  Recording r;
  for (int i = 0; i < 20; ++i) {
    const int first = 50 * i;
    r.path.push_back(segment("w" + std::to_string(i), first, first + 40, word_nats));
    r.path.push_back(segment("<sil>", first + 40, first + 50, -2, true));
    for (int t = first; t < first + 40; ++t) r.speech[size_t(t)] = true;
    r.words.push_back({"w" + std::to_string(i), first / 100.0, (first + 40) / 100.0});
  }
  for (int first = 0; first < 1000; first += 10) {
    const bool in_word = first % 50 < 40;
    r.phones.push_back(segment("AH", first, first + 10, (in_word ? word_nats : -2) + 1));
  }
  return r;
}

TEST(AlignmentCheck, AScriptThatFitsEverywhereMatches) {
  const Recording r = twenty_words();
  const AlignmentCheck check = check_alignment(r.path, r.phones, r.speech, r.words);
  EXPECT_TRUE(check.matches());
  EXPECT_NEAR(check.reference_shortfall_nats, 1.0, 0.01);
  EXPECT_NEAR(check.worst_excess_nats, 0.0, 0.01);
  EXPECT_EQ(check.most_speech_in_silence_s, 0.0);
}

TEST(AlignmentCheck, AFitPoorEverywhereAlikeStillMatches) {
  // Noise or a synthetic voice: the phone loop beats the words by 8 nats per frame throughout.
  // The check measures from the recording's own best-fitting windows, so this is no misfit.
  Recording r = twenty_words();
  for (DecodedSegment& p : r.phones) p.acoustic_score += units(7, p.end_frame - p.first_frame);
  const AlignmentCheck check = check_alignment(r.path, r.phones, r.speech, r.words);
  EXPECT_TRUE(check.matches());
  EXPECT_NEAR(check.reference_shortfall_nats, 8.0, 0.01);
}

TEST(AlignmentCheck, SpeechLeftToSilenceIsLocated) {
  // Words 9–11 are gone from the script: their frames (4.5–6.0 s) became silence, and the
  // stretch from the pause after w8 to w12 holds 1.2 s of speech.
  Recording r = twenty_words();
  std::vector<DecodedSegment> path;
  for (const DecodedSegment& s : r.path) {
    if (s.first_frame >= 450 && s.end_frame <= 600) continue;
    path.push_back(s);
  }
  path.insert(path.begin() + 18, segment("<sil>", 450, 600, -20, true));
  for (int t = 450; t < 600; ++t) r.speech[size_t(t)] = t < 570;
  Transcript words = r.words;
  words.erase(words.begin() + 9, words.begin() + 12);
  const AlignmentCheck check = check_alignment(path, r.phones, r.speech, words);
  ASSERT_EQ(check.unscripted_speech.size(), 1u);
  const UnscriptedSpeech& s = check.unscripted_speech[0];
  EXPECT_DOUBLE_EQ(s.start_s, 4.4);  // the silence after w8 starts the stretch
  EXPECT_DOUBLE_EQ(s.end_s, 6.0);
  EXPECT_NEAR(s.speech_s, 1.2, 1e-9);
  EXPECT_EQ(s.words_before, 9u);  // after w0 … w8
  EXPECT_FALSE(check.matches());
}

TEST(AlignmentCheck, LessSpeechInASilenceThanTheLimitIsABreath) {
  Recording r = twenty_words();
  // 0.9 s of loud frames inside one long pause (a laugh, a breath).
  r.path[1] = segment("<sil>", 40, 150, -2, true);
  r.path.erase(r.path.begin() + 2, r.path.begin() + 6);  // w1, w2 and their pauses
  for (int t = 40; t < 150; ++t) r.speech[size_t(t)] = t < 40 + int(kMostSpeechInSilenceS * 100) - 10;
  const AlignmentCheck check = check_alignment(r.path, r.phones, r.speech, r.words);
  EXPECT_TRUE(check.unscripted_speech.empty());
  EXPECT_NEAR(check.most_speech_in_silence_s, kMostSpeechInSilenceS - 0.1, 1e-9);
}

TEST(AlignmentCheck, WordsThatDoNotFitTheSoundAreLocated) {
  // Words 8–10 (4.0–5.4 s) were laid over other sounds: 7 nats per frame worse than elsewhere.
  Recording r = twenty_words();
  for (DecodedSegment& s : r.path)
    if (!s.filler && s.first_frame >= 400 && s.end_frame <= 550) s.acoustic_score -= units(7, s.end_frame - s.first_frame);
  const AlignmentCheck check = check_alignment(r.path, r.phones, r.speech, r.words);
  ASSERT_EQ(check.misfits.size(), 1u);
  const Misfit& m = check.misfits[0];
  // The windows over the limit are those a 1 s window covers with enough bad frames; the region
  // they span holds the bad words and at most a window's length around them.
  EXPECT_GE(m.start_s, 3.0);
  EXPECT_LE(m.start_s, 4.0);
  EXPECT_GE(m.end_s, 5.4);
  EXPECT_LE(m.end_s, 6.4);
  EXPECT_LE(m.first_word, 8u);
  EXPECT_GE(m.end_word, 11u);
  EXPECT_GT(m.excess_nats, kMostFitExcessNats);
  EXPECT_LT(m.excess_nats, 7 * 120.0 / 100.0);  // 3 words × 40 frames of the 100 in a window
  EXPECT_DOUBLE_EQ(check.worst_excess_nats, m.excess_nats);
  EXPECT_FALSE(check.matches());
}

TEST(AlignmentCheck, ASlightlyWorseStretchIsNoMisfit) {
  Recording r = twenty_words();
  for (DecodedSegment& s : r.path)
    if (!s.filler && s.first_frame >= 400 && s.end_frame <= 550) s.acoustic_score -= units(3, s.end_frame - s.first_frame);
  EXPECT_TRUE(check_alignment(r.path, r.phones, r.speech, r.words).matches());
}

TEST(AlignmentCheck, WordsOnARecordingWithoutSpeechDoNotMatch) {
  Recording r = twenty_words();
  std::fill(r.speech.begin(), r.speech.end(), false);
  AlignmentCheck check = check_alignment(r.path, r.phones, r.speech, r.words);
  EXPECT_TRUE(check.too_little_speech);
  EXPECT_FALSE(check.matches());
  // One word's worth of speech per word is enough.
  for (size_t t = 0; t < size_t(kLeastSpeechPerWordS * 100) * r.words.size(); ++t) r.speech[t] = true;
  check = check_alignment(r.path, r.phones, r.speech, r.words);
  EXPECT_FALSE(check.too_little_speech);
  EXPECT_DOUBLE_EQ(check.speech_s, kLeastSpeechPerWordS * double(r.words.size()));
}

TEST(AlignmentCheck, AMisfitOverMostOfTheRecordingIsFound) {
  // A script that drifts: from word 4 on, every word fits 7 nats per frame worse.
  Recording r = twenty_words();
  for (DecodedSegment& s : r.path)
    if (!s.filler && s.first_frame >= 200) s.acoustic_score -= units(7, s.end_frame - s.first_frame);
  const AlignmentCheck check = check_alignment(r.path, r.phones, r.speech, r.words);
  ASSERT_EQ(check.misfits.size(), 1u);
  EXPECT_NEAR(check.reference_shortfall_nats, 1.0, 0.01);  // the first 2 s fit
  EXPECT_LE(check.misfits[0].start_s, 2.0);
  EXPECT_DOUBLE_EQ(check.misfits[0].end_s, 10.0);
  EXPECT_EQ(check.misfits[0].end_word, 20u);
}

TEST(AlignmentCheck, NothingToCheckMatches) {
  EXPECT_TRUE(check_alignment({}, {}, {}, {}).matches());
  // Shorter than one window: the one window is the reference.
  const std::vector<DecodedSegment> path{segment("hi", 0, 30, -30)}, phones{segment("HH", 0, 30, -10)};
  const AlignmentCheck check = check_alignment(path, phones, std::vector<bool>(30, true), {{"hi", 0.0, 0.3}});
  EXPECT_TRUE(check.matches());
  EXPECT_NEAR(check.reference_shortfall_nats, 20.0, 0.01);
}

}  // namespace
}  // namespace gesturegen
