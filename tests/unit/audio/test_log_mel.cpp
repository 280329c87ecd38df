// The log-Mel front end against an independent computation written here from the definition
// (librosa 0.7 melspectrogram + power_to_db as DESIGN §8 fixes it): reflect padding, a direct
// O(N²) DFT of each Hann-windowed frame, Slaney mel filters from their formula, dB relative to
// the maximum with an 80 dB floor. Every bin must agree within 0.05 dB. librosa itself is the
// oracle of tests/oracles/test_log_mel_librosa.py (ctest oracles.*, in tools/venvs/oracles).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "core/audio/log_mel.h"
#include "core/audio/mel_filterbank.h"
#include "core/audio/real_fft.h"
#include "core/common/input_error.h"

namespace gesturegen {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kRate = 16000, kFft = 1024, kHop = 512, kMels = 128;

// --- The reference, written out as plainly as possible -----------------------------------

// Slaney's mel scale: 3 mels per 200 Hz up to 1 kHz, then 27 mels per factor 6.4.
double slaney_mel(double hz) { return hz < 1000 ? 3.0 * hz / 200.0 : 15.0 + 27.0 * std::log(hz / 1000.0) / std::log(6.4); }
double slaney_hz(double mel) { return mel < 15 ? 200.0 * mel / 3.0 : 1000.0 * std::pow(6.4, (mel - 15.0) / 27.0); }

// Triangles between equally mel-spaced edges, each with area scaled to 2/(right − left).
std::vector<std::vector<double>> reference_filters() {
  std::vector<double> edge(kMels + 2);
  for (int i = 0; i < kMels + 2; ++i) edge[i] = slaney_hz(slaney_mel(8000.0) * i / (kMels + 1));
  std::vector<std::vector<double>> filters(kMels, std::vector<double>(kFft / 2 + 1, 0.0));
  for (int m = 0; m < kMels; ++m)
    for (int k = 0; k <= kFft / 2; ++k) {
      const double f = k * double(kRate) / kFft;
      double tri = 0;
      if (f > edge[m] && f <= edge[m + 1]) tri = (f - edge[m]) / (edge[m + 1] - edge[m]);
      else if (f > edge[m + 1] && f < edge[m + 2]) tri = (edge[m + 2] - f) / (edge[m + 2] - edge[m + 1]);
      filters[m][k] = tri * 2.0 / (edge[m + 2] - edge[m]);
    }
  return filters;
}

// mels × frames, in dB; needs n > 512 (the reflection then never wraps).
std::vector<std::vector<double>> reference_log_mel(const std::vector<float>& x) {
  const int n = static_cast<int>(x.size());
  std::vector<double> padded;
  for (int i = kFft / 2; i >= 1; --i) padded.push_back(x[i]);  // x[512] … x[1]
  padded.insert(padded.end(), x.begin(), x.end());
  for (int i = n - 2; i >= n - 1 - kFft / 2; --i) padded.push_back(x[i]);  // x[n−2] … x[n−513]
  const int frames = 1 + (static_cast<int>(padded.size()) - kFft) / kHop;

  std::vector<double> cos_table(kFft), sin_table(kFft);
  for (int i = 0; i < kFft; ++i) {
    cos_table[i] = std::cos(2 * kPi * i / kFft);
    sin_table[i] = std::sin(2 * kPi * i / kFft);
  }
  const auto filters = reference_filters();
  std::vector<std::vector<double>> power(kMels, std::vector<double>(frames));
  std::vector<double> windowed(kFft), bin_power(kFft / 2 + 1);
  for (int t = 0; t < frames; ++t) {
    for (int i = 0; i < kFft; ++i) windowed[i] = padded[t * kHop + i] * (0.5 - 0.5 * cos_table[i]);
    for (int k = 0; k <= kFft / 2; ++k) {
      double re = 0, im = 0;
      for (int i = 0; i < kFft; ++i) {
        const int phase = (k * i) % kFft;
        re += windowed[i] * cos_table[phase];
        im -= windowed[i] * sin_table[phase];
      }
      bin_power[k] = re * re + im * im;
    }
    for (int m = 0; m < kMels; ++m) {
      double s = 0;
      for (int k = 0; k <= kFft / 2; ++k) s += filters[m][k] * bin_power[k];
      power[m][t] = s;
    }
  }
  double peak = 0;
  for (const auto& row : power) peak = std::max(peak, *std::max_element(row.begin(), row.end()));
  std::vector<std::vector<double>> db(kMels, std::vector<double>(frames));
  double top = -1e300;
  for (int m = 0; m < kMels; ++m)
    for (int t = 0; t < frames; ++t) {
      db[m][t] = 10 * std::log10(std::max(power[m][t], 1e-10)) - 10 * std::log10(std::max(peak, 1e-10));
      top = std::max(top, db[m][t]);
    }
  for (auto& row : db)
    for (double& v : row) v = std::max(v, top - 80.0);
  return db;
}

// --- Test signals ------------------------------------------------------------------------

std::vector<float> chirp(int n) {  // 60 Hz → 7.5 kHz, linear sweep
  std::vector<float> x(n);
  const double f0 = 60, f1 = 7500, duration = double(n) / kRate;
  for (int i = 0; i < n; ++i) {
    const double t = double(i) / kRate;
    x[i] = static_cast<float>(0.8 * std::sin(2 * kPi * (f0 * t + 0.5 * (f1 - f0) / duration * t * t)));
  }
  return x;
}

std::vector<float> tone_mix(int n) {
  std::vector<float> x(n);
  for (int i = 0; i < n; ++i) {
    const double t = double(i) / kRate;
    x[i] = static_cast<float>(0.5 * std::sin(2 * kPi * 220 * t) + 0.25 * std::sin(2 * kPi * 1000 * t + 0.3) +
                              0.1 * std::sin(2 * kPi * 3150 * t + 1.1) + 0.02 * std::sin(2 * kPi * 6400 * t));
  }
  return x;
}

std::vector<float> noise(int n, unsigned seed) {
  std::mt19937 engine(seed);
  std::uniform_real_distribution<float> uniform(-0.5f, 0.5f);
  std::vector<float> x(n);
  for (float& v : x) v = uniform(engine);
  return x;
}

void expect_matches_reference(const std::vector<float>& signal, const char* name) {
  const LogMelSpectrogram ours = log_mel(signal);
  const auto reference = reference_log_mel(signal);
  ASSERT_EQ(ours.mels, kMels) << name;
  ASSERT_EQ(ours.frames, static_cast<int>(reference[0].size())) << name;
  double worst = 0;
  int worst_mel = 0, worst_frame = 0;
  for (int m = 0; m < kMels; ++m)
    for (int t = 0; t < ours.frames; ++t) {
      const double diff = std::fabs(ours.at(m, t) - reference[m][t]);
      if (diff > worst) worst = diff, worst_mel = m, worst_frame = t;
    }
  EXPECT_LE(worst, 0.05) << name << ": worst at mel " << worst_mel << ", frame " << worst_frame;
}

TEST(LogMel, ChirpMatchesDirectDftAndSlaneyFormula) { expect_matches_reference(chirp(20000), "chirp"); }
TEST(LogMel, ToneMixMatchesDirectDftAndSlaneyFormula) { expect_matches_reference(tone_mix(16001), "tone mix"); }
TEST(LogMel, SeededNoiseMatchesDirectDftAndSlaneyFormula) { expect_matches_reference(noise(9000, 1234u), "noise"); }

TEST(LogMel, QuietTonesBelowTheFloorAreClippedAt80DbBelowTheMax) {
  // 1 kHz at full scale plus 4 kHz 100 dB lower: the 4 kHz bands sit on the −80 dB floor.
  std::vector<float> x(12000);
  for (size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<float>(std::sin(2 * kPi * 1000 * i / kRate) + 1e-5 * std::sin(2 * kPi * 4000 * i / kRate));
  expect_matches_reference(x, "tone + quiet tone");
  const LogMelSpectrogram s = log_mel(x);
  EXPECT_FLOAT_EQ(*std::max_element(s.values.begin(), s.values.end()), 0.0f);
  EXPECT_FLOAT_EQ(*std::min_element(s.values.begin(), s.values.end()), -80.0f);
}

TEST(LogMel, A1kHzTonePeaksInTheBandCentredNearest1kHz) {
  std::vector<float> x(16000);
  for (size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(0.5 * std::sin(2 * kPi * 1000 * i / kRate));
  const LogMelSpectrogram s = log_mel(x);
  // The band whose centre (edge m + 1 of the 130 mel-spaced edges) is nearest 1 kHz.
  int nearest = 0;
  for (int m = 0; m < kMels; ++m)
    if (std::fabs(slaney_hz(slaney_mel(8000.0) * (m + 1) / (kMels + 1)) - 1000) <
        std::fabs(slaney_hz(slaney_mel(8000.0) * (nearest + 1) / (kMels + 1)) - 1000))
      nearest = m;
  EXPECT_EQ(nearest, 42);
  for (int t = 2; t < s.frames - 2; ++t) {  // away from the padded edges
    int loudest = 0;
    for (int m = 1; m < kMels; ++m)
      if (s.at(m, t) > s.at(loudest, t)) loudest = m;
    EXPECT_EQ(loudest, nearest) << "frame " << t;
  }
}

TEST(LogMel, ShapeIs128ByOnePlusFloorNOver512) {
  EXPECT_EQ(log_mel(noise(36267, 7u)).frames, 71);  // one 34-frame segment's audio, centred
  EXPECT_EQ(log_mel(noise(512, 7u)).frames, 2);
  EXPECT_EQ(log_mel(noise(511, 7u)).frames, 1);
  EXPECT_EQ(log_mel(noise(1, 7u)).frames, 1);  // reflect padding of one sample repeats it
  const LogMelSpectrogram s = log_mel(noise(5000, 7u));
  EXPECT_EQ(s.mels, 128);
  EXPECT_EQ(s.values.size(), size_t(128) * s.frames);
  EXPECT_EQ(log_mel_frame_count(36267), 71);
}

TEST(LogMel, SilenceGivesZeroDbEverywhereLikeLibrosa) {
  const LogMelSpectrogram s = log_mel(std::vector<float>(4000, 0.0f));
  for (float v : s.values) ASSERT_EQ(v, 0.0f);
}

TEST(LogMel, EmptyOrNonFiniteInputIsAnInputError) {
  EXPECT_THROW(log_mel({}), InputError);
  std::vector<float> x(2000, 0.1f);
  x[1500] = std::nanf("");
  try {
    log_mel(x);
    FAIL() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("samples[1500]"), std::string::npos) << e.what();
  }
}

// --- Segments ------------------------------------------------------------------------------

TEST(LogMelSegments, ThirtyFourPoseFramesAt15FpsAre70LogMelFrames) {
  EXPECT_EQ(log_mel_frames_per_segment(34, 15.0), 70);  // round(69.83)
  EXPECT_EQ(log_mel_frames_per_segment(15, 15.0), 30);  // round((16000 − 1024)/512 + 1) = round(30.25)
}

// A clip whose every value is its frame index, so slices show where they came from.
LogMelSpectrogram indexed_clip(int frames) {
  LogMelSpectrogram clip;
  clip.mels = 3;
  clip.frames = frames;
  clip.values.resize(size_t(3) * frames);
  for (int m = 0; m < 3; ++m)
    for (int t = 0; t < frames; ++t) clip.values[size_t(m) * frames + t] = float(t);
  return clip;
}

TEST(LogMelSegments, SliceStartsAtTheReferencesFlooredProportionalFrame) {
  const LogMelSpectrogram clip = indexed_clip(300);
  // Pose frame 20 of 140 → floor(20/140 · 300) = floor(42.857) = 42.
  const LogMelSpectrogram segment = log_mel_frames_for_segment(clip, 20, 140);
  ASSERT_EQ(segment.frames, 70);
  ASSERT_EQ(segment.mels, 3);
  for (int j = 0; j < 70; ++j)
    for (int m = 0; m < 3; ++m) EXPECT_EQ(segment.at(m, j), 42.0f + j);
}

TEST(LogMelSegments, FramesPastTheClipEndAreMirroredWithTheEdgeRepeated) {
  const LogMelSpectrogram clip = indexed_clip(100);
  // Pose frame 40 of 50 → first = 80; frames 80…99, then 99, 98, … (numpy 'symmetric').
  const LogMelSpectrogram segment = log_mel_frames_for_segment(clip, 40, 50);
  ASSERT_EQ(segment.frames, 70);
  for (int j = 0; j < 20; ++j) EXPECT_EQ(segment.at(0, j), 80.0f + j);
  for (int j = 20; j < 70; ++j) EXPECT_EQ(segment.at(0, j), 99.0f - (j - 20));
}

TEST(LogMelSegments, ALoneSegmentsAudioKeepsItsFirst70Of71Frames) {
  const std::vector<float> audio = noise(36267, 99u);
  const LogMelSpectrogram whole = log_mel(audio);
  ASSERT_EQ(whole.frames, 71);
  const LogMelSpectrogram segment = log_mel_frames_for_segment(whole, 0, 34);
  ASSERT_EQ(segment.frames, 70);
  for (int m = 0; m < 128; ++m)
    for (int t = 0; t < 70; ++t) ASSERT_EQ(segment.at(m, t), whole.at(m, t));
}

TEST(LogMelSegments, BadArgumentsAreInputErrors) {
  const LogMelSpectrogram clip = indexed_clip(10);
  EXPECT_THROW(log_mel_frames_for_segment(clip, 5, 5), InputError);
  EXPECT_THROW(log_mel_frames_for_segment(clip, -1, 5), InputError);
  EXPECT_THROW(log_mel_frames_for_segment(clip, 0, 0), InputError);
  EXPECT_THROW(log_mel_frames_for_segment(LogMelSpectrogram{}, 0, 5), InputError);
  EXPECT_THROW(log_mel_frames_for_segment(clip, 0, 5, 0), InputError);
}

// --- The filterbank's own properties -----------------------------------------------------

TEST(SlaneyMelFilterbank, EveryFilterHasUnitAreaInHertz) {
  // Slaney normalisation scales each triangle of base (f_{m+2} − f_m) to height 2/(f_{m+2} − f_m),
  // so its area in Hz is 1; sampled at 15.625 Hz bins, the sum of weights × bin width is ≈ 1
  // once a triangle spans enough bins to be sampled well.
  const MelFilterbank bank = slaney_mel_filterbank(kRate, kFft, kMels, 0.0, 8000.0);
  ASSERT_EQ(bank.mels, kMels);
  ASSERT_EQ(bank.bins, kFft / 2 + 1);
  const double bin_hz = double(kRate) / kFft;
  for (int m = 0; m < kMels; ++m) {
    double area = 0;
    for (int k = 0; k < bank.bins; ++k) area += bank.weights[size_t(m) * bank.bins + k] * bin_hz;
    const int span = bank.last_bin[m] - bank.first_bin[m];
    if (span >= 8) EXPECT_NEAR(area, 1.0, 0.02) << "mel " << m;
    EXPECT_GT(span, 0) << "mel " << m << " has no bins";
  }
}

TEST(SlaneyMelFilterbank, ScaleIsLinearBelow1kHzAndLogarithmicAbove) {
  EXPECT_NEAR(hz_to_mel_slaney(1000.0), 15.0, 1e-12);
  EXPECT_NEAR(hz_to_mel_slaney(500.0), 7.5, 1e-12);
  EXPECT_NEAR(hz_to_mel_slaney(6400.0), 15.0 + 27.0, 1e-9);  // 27 mels per factor 6.4
  for (double hz : {0.0, 123.0, 999.0, 1000.0, 2500.0, 8000.0}) EXPECT_NEAR(mel_to_hz_slaney(hz_to_mel_slaney(hz)), hz, 1e-9);
}

// --- The FFT on its own ----------------------------------------------------------------------

TEST(RealFft, MatchesADirectDftForPowersOfTwoAndOtherLengths) {
  for (int n : {2, 4, 8, 64, 999, 1000, 1024}) {
    const std::vector<float> x = noise(n, static_cast<unsigned>(n));
    std::vector<double> signal(x.begin(), x.end());
    std::vector<std::complex<double>> spectrum;
    RealFft(n).forward(signal.data(), spectrum);
    ASSERT_EQ(spectrum.size(), size_t(n / 2 + 1));
    for (int k = 0; k <= n / 2; ++k) {
      std::complex<double> direct = 0;
      for (int t = 0; t < n; ++t) direct += signal[t] * std::polar(1.0, -2 * kPi * double(k) * t / n);
      EXPECT_NEAR(std::abs(spectrum[k] - direct), 0.0, 1e-9 * n) << "n " << n << " bin " << k;
    }
  }
}

TEST(RealFft, RejectsLengthsBelowTwo) {
  EXPECT_THROW(RealFft(1), std::invalid_argument);
  EXPECT_THROW(RealFft(0), std::invalid_argument);
  EXPECT_THROW(RealFft(-8), std::invalid_argument);
}

TEST(RealFft, OneInstanceGivesTheSameSpectrumOnEveryCall) {
  // The plan's buffers are reused: a second call must not see the first call's data.
  const std::vector<float> a = noise(1024, 1u), b = noise(1024, 2u);
  const std::vector<double> first(a.begin(), a.end()), second(b.begin(), b.end());
  const RealFft fft(1024);
  std::vector<std::complex<double>> before, other, after;
  fft.forward(first.data(), before);
  fft.forward(second.data(), other);
  fft.forward(first.data(), after);
  EXPECT_EQ(before, after);
  EXPECT_NE(before, other);
}

}  // namespace
}  // namespace gesturegen
