// Speech frames by loudness: digital silence, noise floors, constant signals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/speech/speech_activity.h"

namespace gesturegen {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A 200 Hz tone of `amplitude` over samples [first, end).
void add_tone(std::vector<float>& samples, size_t first, size_t end, double amplitude) {
  for (size_t i = first; i < end; ++i) samples[i] += float(amplitude * std::sin(2 * kPi * 200.0 * double(i) / 16000.0));
}

void add_noise(std::vector<float>& samples, double rms, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<float> normal(0.f, float(rms));
  for (float& s : samples) s += normal(random);
}

// Frames t whose whole 25 ms window lies in [first, end) samples, and those that touch it.
bool frame_inside(size_t t, size_t first, size_t end) { return t * 160 >= first && t * 160 + 400 <= end; }
bool frame_touches(size_t t, size_t first, size_t end) { return t * 160 < end && t * 160 + 400 > first; }

void expect_bursts(const std::vector<bool>& speech, const std::vector<std::pair<size_t, size_t>>& bursts) {
  for (size_t t = 0; t < speech.size(); ++t) {
    bool inside = false, touches = false;
    for (const auto& [first, end] : bursts) inside |= frame_inside(t, first, end), touches |= frame_touches(t, first, end);
    if (inside) EXPECT_TRUE(speech[t]) << "frame " << t;
    if (!touches) EXPECT_FALSE(speech[t]) << "frame " << t;
  }
}

TEST(SpeechFrames, OneEntryPer10Ms) {
  EXPECT_EQ(speech_frames(std::vector<float>(16000)).size(), 100u);
  EXPECT_EQ(speech_frames(std::vector<float>(16159)).size(), 100u);
  EXPECT_TRUE(speech_frames({}).empty());
}

TEST(SpeechFrames, DigitalSilenceHasNoSpeech) {
  for (const bool s : speech_frames(std::vector<float>(32000, 0.f))) EXPECT_FALSE(s);
}

TEST(SpeechFrames, BurstsBetweenDigitalSilenceAreSpeech) {
  std::vector<float> samples(48000, 0.f);
  add_tone(samples, 8000, 24000, 0.3);
  add_tone(samples, 32000, 40000, 0.01);  // 30 dB quieter: still within 35 dB of the loud level
  expect_bursts(speech_frames(samples), {{8000, 24000}, {32000, 40000}});
}

TEST(SpeechFrames, BurstsOverANoiseFloorAreSpeechAndTheFloorIsNot) {
  std::vector<float> samples(48000, 0.f);
  add_noise(samples, 0.003, 1);  // −50 dBFS
  add_tone(samples, 16000, 32000, 0.3);
  expect_bursts(speech_frames(samples), {{16000, 32000}});
}

TEST(SpeechFrames, AConstantSignalHasNothingThatStandsOut) {
  std::vector<float> noise(32000, 0.f);
  add_noise(noise, 0.1, 2);
  for (const bool s : speech_frames(noise)) EXPECT_FALSE(s);
  std::vector<float> tone(32000, 0.f);
  add_tone(tone, 0, tone.size(), 0.5);
  for (const bool s : speech_frames(tone)) EXPECT_FALSE(s);
}

}  // namespace
}  // namespace gesturegen
