#include "core/speech/speech_activity.h"

#include <algorithm>
#include <cmath>

namespace gesturegen {

namespace {

constexpr size_t kHop = 160, kWindow = 400;  // 10 ms, 25 ms at 16 kHz
constexpr double kFloorDb = -120.0;          // level of digital silence
constexpr double kLoudReachDb = 35.0;
constexpr double kLeastContrastDb = 10.0;

double percentile(std::vector<double> values, double q) {
  const size_t k = std::min(values.size() - 1, size_t(q * double(values.size())));
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k];
}

}  // namespace

std::vector<bool> speech_frames(const std::vector<float>& samples) {
  const size_t frames = samples.size() / kHop;
  std::vector<bool> speech(frames, false);
  if (frames == 0) return speech;
  std::vector<double> level(frames);
  for (size_t t = 0; t < frames; ++t) {
    const size_t first = t * kHop, end = std::min(samples.size(), first + kWindow);
    double power = 0;
    for (size_t i = first; i < end; ++i) power += double(samples[i]) * double(samples[i]);
    power /= double(end - first);
    level[t] = std::max(kFloorDb, 10.0 * std::log10(power + 1e-30));
  }
  const double quiet = percentile(level, 0.10), loud = percentile(level, 0.99);
  if (loud - quiet < kLeastContrastDb) return speech;
  const double threshold = std::max(0.5 * (quiet + loud), loud - kLoudReachDb);
  for (size_t t = 0; t < frames; ++t) speech[t] = level[t] > threshold;
  return speech;
}

}  // namespace gesturegen
