#include "core/audio/real_fft.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace gesturegen {

RealFft::RealFft(int n) : n_(n), half_(n / 2) {
  if (n < 4 || (n & (n - 1)) != 0) throw std::invalid_argument("RealFft: size must be a power of two >= 4");
  int bits = 0;
  while ((1 << bits) < half_) ++bits;
  bit_reversed_.resize(half_);
  for (int i = 0; i < half_; ++i) {
    int r = 0;
    for (int b = 0; b < bits; ++b) r |= ((i >> b) & 1) << (bits - 1 - b);
    bit_reversed_[i] = r;
  }
  twiddle_.resize(half_ + 1);
  const double pi = std::acos(-1.0);
  for (int k = 0; k <= half_; ++k) twiddle_[k] = std::polar(1.0, -2.0 * pi * k / n_);
  work_.resize(half_);
}

void RealFft::forward(const double* signal, std::vector<std::complex<double>>& spectrum) const {
  // Pack z[t] = x[2t] + i·x[2t+1], already in bit-reversed order for the in-place FFT.
  std::vector<std::complex<double>>& z = work_;
  for (int t = 0; t < half_; ++t) z[bit_reversed_[t]] = {signal[2 * t], signal[2 * t + 1]};

  // Iterative radix-2 decimation in time over half_ points. The half-length FFT's twiddles
  // exp(−2πi·k/half_) are every other entry of twiddle_.
  for (int span = 1; span < half_; span *= 2) {
    const int stride = half_ / span;  // index step into twiddle_ (which has n = 2·half_ steps per turn)
    for (int start = 0; start < half_; start += 2 * span) {
      for (int j = 0; j < span; ++j) {
        const std::complex<double> w = twiddle_[j * stride];
        const std::complex<double> odd = w * z[start + j + span];
        z[start + j + span] = z[start + j] - odd;
        z[start + j] += odd;
      }
    }
  }

  // Split: with Z the transform of z, the even- and odd-sample transforms are
  //   E[k] = (Z[k] + conj(Z[M−k])) / 2,  O[k] = (Z[k] − conj(Z[M−k])) / (2i),
  // and X[k] = E[k] + exp(−2πi·k/n) · O[k] for k = 0 … M (indices of Z modulo M = n/2).
  spectrum.resize(static_cast<size_t>(half_) + 1);
  const std::complex<double> minus_half_i(0.0, -0.5);
  for (int k = 0; k <= half_; ++k) {
    const std::complex<double> zk = z[k % half_];
    const std::complex<double> zm = std::conj(z[(half_ - k) % half_]);
    const std::complex<double> even = 0.5 * (zk + zm);
    const std::complex<double> odd = minus_half_i * (zk - zm);
    spectrum[k] = even + twiddle_[k] * odd;
  }
}

}  // namespace gesturegen
