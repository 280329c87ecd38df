#pragma once
// Slaney-style mel filters as librosa.filters.mel(htk=False, norm="slaney") builds them
// (Slaney's Auditory Toolbox): the mel scale is linear below 1 kHz and logarithmic above,
//   mel(f) = f / (200/3)                                  for f < 1000 Hz
//   mel(f) = 15 + ln(f / 1000) / (ln 6.4 / 27)            for f ≥ 1000 Hz,
// n_mels + 2 edge frequencies equally spaced in mel between fmin and fmax, triangular filters
// over the FFT bin frequencies k·sample_rate/n_fft (k = 0 … n_fft/2), each scaled by
// 2 / (f_{m+2} − f_m) so that every filter has the same area (Slaney normalisation).
#include <vector>

namespace gesturegen {

double hz_to_mel_slaney(double hz);
double mel_to_hz_slaney(double mel);

struct MelFilterbank {
  int mels = 0;
  int bins = 0;                 // n_fft / 2 + 1
  std::vector<double> weights;  // mels × bins, row-major: weights[m * bins + k]
  std::vector<int> first_bin;   // per mel: first bin with a non-zero weight (== last_bin: none)
  std::vector<int> last_bin;    // per mel: one past the last bin with a non-zero weight
};

// fmin/fmax in Hz, 0 ≤ fmin < fmax ≤ sample_rate / 2.
MelFilterbank slaney_mel_filterbank(int sample_rate, int n_fft, int mels, double fmin_hz, double fmax_hz);

}  // namespace gesturegen
