#include "core/audio/mel_filterbank.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gesturegen {

namespace {
constexpr double kLinearHzPerMel = 200.0 / 3.0;
constexpr double kLogBreakHz = 1000.0;
constexpr double kLogBreakMel = kLogBreakHz / kLinearHzPerMel;  // 15
const double kLogStep = std::log(6.4) / 27.0;                   // mels are ln(6.4)/27 apart above 1 kHz
}  // namespace

double hz_to_mel_slaney(double hz) {
  if (hz < kLogBreakHz) return hz / kLinearHzPerMel;
  return kLogBreakMel + std::log(hz / kLogBreakHz) / kLogStep;
}

double mel_to_hz_slaney(double mel) {
  if (mel < kLogBreakMel) return mel * kLinearHzPerMel;
  return kLogBreakHz * std::exp(kLogStep * (mel - kLogBreakMel));
}

MelFilterbank slaney_mel_filterbank(int sample_rate, int n_fft, int mels, double fmin_hz, double fmax_hz) {
  if (sample_rate <= 0 || n_fft < 2 || mels < 1 || fmin_hz < 0 || fmax_hz <= fmin_hz)
    throw std::invalid_argument("slaney_mel_filterbank: bad parameters");
  MelFilterbank bank;
  bank.mels = mels;
  bank.bins = n_fft / 2 + 1;
  bank.weights.assign(static_cast<size_t>(mels) * bank.bins, 0.0);
  bank.first_bin.assign(mels, 0);
  bank.last_bin.assign(mels, 0);

  // Edge frequencies, equally spaced on the mel scale (librosa: mel_frequencies).
  const double mel_lo = hz_to_mel_slaney(fmin_hz), mel_hi = hz_to_mel_slaney(fmax_hz);
  std::vector<double> edge_hz(static_cast<size_t>(mels) + 2);
  for (int i = 0; i < mels + 2; ++i)
    edge_hz[i] = mel_to_hz_slaney(mel_lo + (mel_hi - mel_lo) * i / double(mels + 1));

  for (int m = 0; m < mels; ++m) {
    const double lower = edge_hz[m], centre = edge_hz[m + 1], upper = edge_hz[m + 2];
    const double area_scale = 2.0 / (upper - lower);
    int first = bank.bins, last = 0;
    for (int k = 0; k < bank.bins; ++k) {
      const double f = double(k) * sample_rate / n_fft;
      const double rising = (f - lower) / (centre - lower);
      const double falling = (upper - f) / (upper - centre);
      const double w = std::max(0.0, std::min(rising, falling));
      if (w > 0) {
        bank.weights[static_cast<size_t>(m) * bank.bins + k] = w * area_scale;
        first = std::min(first, k);
        last = k + 1;
      }
    }
    bank.first_bin[m] = first < last ? first : 0;
    bank.last_bin[m] = first < last ? last : 0;
  }
  return bank;
}

}  // namespace gesturegen
