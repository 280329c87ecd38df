#include "core/audio/log_mel.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>

#include "core/audio/mel_filterbank.h"
#include "core/audio/real_fft.h"
#include "core/common/input_error.h"

namespace gesturegen {

namespace {

// numpy.pad(mode='reflect') index for position i (may be < 0 or ≥ n) of an n-sample signal:
// a triangle wave of period 2(n − 1) that does not repeat the edge samples.
size_t reflect_index(long long i, long long n) {
  if (n == 1) return 0;
  const long long period = 2 * (n - 1);
  long long m = i % period;
  if (m < 0) m += period;
  return static_cast<size_t>(m < n ? m : period - m);
}

// numpy.pad(mode='symmetric') index: period 2n, the edge sample repeated.
int symmetric_index(long long i, long long n) {
  const long long period = 2 * n;
  long long m = i % period;
  if (m < 0) m += period;
  return static_cast<int>(m < n ? m : period - 1 - m);
}

const MelFilterbank& log_mel_filterbank() {
  static const MelFilterbank bank =
      slaney_mel_filterbank(kLogMelSampleRate, kLogMelFftSize, kLogMelBands, 0.0, kLogMelMaxHz);
  return bank;
}

}  // namespace

int log_mel_frame_count(size_t samples) { return 1 + static_cast<int>(samples / kLogMelHop); }

LogMelSpectrogram log_mel(const std::vector<float>& samples) {
  if (samples.empty()) throw InputError("log_mel", "samples", "is empty");
  for (size_t i = 0; i < samples.size(); ++i)
    if (!std::isfinite(samples[i]))
      throw InputError("log_mel", "samples[" + std::to_string(i) + "]", "is not a finite number");

  const long long n = static_cast<long long>(samples.size());
  const int frames = log_mel_frame_count(samples.size());
  const MelFilterbank& bank = log_mel_filterbank();
  const RealFft fft(kLogMelFftSize);

  std::vector<double> window(kLogMelFftSize);
  const double pi = std::acos(-1.0);
  for (int k = 0; k < kLogMelFftSize; ++k) window[k] = 0.5 - 0.5 * std::cos(2.0 * pi * k / kLogMelFftSize);

  std::vector<double> power(static_cast<size_t>(kLogMelBands) * frames);  // mels × frames
  std::vector<double> frame(kLogMelFftSize), bin_power(fft.bins());
  std::vector<std::complex<double>> spectrum;
  constexpr int kPad = kLogMelFftSize / 2;
  for (int t = 0; t < frames; ++t) {
    const long long first = static_cast<long long>(t) * kLogMelHop - kPad;  // in input samples
    for (int k = 0; k < kLogMelFftSize; ++k) {
      const long long i = first + k;
      const double x = (i >= 0 && i < n) ? samples[static_cast<size_t>(i)] : samples[reflect_index(i, n)];
      frame[k] = window[k] * x;
    }
    fft.forward(frame.data(), spectrum);
    for (int k = 0; k < fft.bins(); ++k) bin_power[k] = std::norm(spectrum[k]);
    for (int m = 0; m < kLogMelBands; ++m) {
      const double* w = &bank.weights[static_cast<size_t>(m) * bank.bins];
      double sum = 0;
      for (int k = bank.first_bin[m]; k < bank.last_bin[m]; ++k) sum += w[k] * bin_power[k];
      power[static_cast<size_t>(m) * frames + t] = sum;
    }
  }

  // power_to_db(ref=np.max, amin=1e-10, top_db=80).
  const double reference = std::max(*std::max_element(power.begin(), power.end()), kLogMelAmin);
  const double reference_db = 10.0 * std::log10(reference);
  std::vector<double> db(power.size());
  for (size_t i = 0; i < power.size(); ++i) db[i] = 10.0 * std::log10(std::max(power[i], kLogMelAmin)) - reference_db;
  const double floor_db = *std::max_element(db.begin(), db.end()) - kLogMelTopDb;

  LogMelSpectrogram result;
  result.mels = kLogMelBands;
  result.frames = frames;
  result.values.resize(db.size());
  for (size_t i = 0; i < db.size(); ++i) result.values[i] = static_cast<float>(std::max(db[i], floor_db));
  return result;
}

int log_mel_frames_per_segment(int segment_pose_frames, double pose_fps) {
  const double frames =
      (segment_pose_frames / pose_fps * kLogMelSampleRate - kLogMelFftSize) / kLogMelHop + 1;
  return static_cast<int>(std::nearbyint(frames));  // round half to even, like Python 3's round()
}

LogMelSpectrogram log_mel_frames_for_segment(const LogMelSpectrogram& clip, int first_pose_frame,
                                             int clip_pose_frames, int segment_pose_frames, double pose_fps) {
  const std::string source = "log_mel_frames_for_segment";
  if (clip.frames <= 0 || clip.mels <= 0) throw InputError(source, "clip", "has no log-Mel frames");
  if (clip_pose_frames <= 0)
    throw InputError(source, "clip_pose_frames", "must be positive, got " + std::to_string(clip_pose_frames));
  if (first_pose_frame < 0 || first_pose_frame >= clip_pose_frames)
    throw InputError(source, "first_pose_frame",
                     std::to_string(first_pose_frame) + " is outside the clip's " +
                         std::to_string(clip_pose_frames) + " pose frames");
  if (segment_pose_frames <= 0 || !(pose_fps > 0))
    throw InputError(source, "segment_pose_frames", "must be positive at a positive fps");
  const int count = log_mel_frames_per_segment(segment_pose_frames, pose_fps);
  if (count <= 0)
    throw InputError(source, "segment_pose_frames",
                     std::to_string(segment_pose_frames) + " frames are shorter than one FFT window");

  const long long first = static_cast<long long>(
      std::floor(double(first_pose_frame) / double(clip_pose_frames) * double(clip.frames)));
  LogMelSpectrogram segment;
  segment.mels = clip.mels;
  segment.frames = count;
  segment.values.resize(static_cast<size_t>(clip.mels) * count);
  for (int j = 0; j < count; ++j) {
    const int source_frame = symmetric_index(first + j, clip.frames);
    for (int m = 0; m < clip.mels; ++m)
      segment.values[static_cast<size_t>(m) * count + j] = clip.at(m, source_frame);
  }
  return segment;
}

}  // namespace gesturegen
