#pragma once
// The discrete Fourier transform of a real signal whose length is a power of two, by one
// radix-2 complex FFT of half the length (even samples as real parts, odd as imaginary parts)
// and the usual split into the n/2 + 1 non-negative-frequency bins. Written here so the log-Mel
// front end needs no FFT library (DESIGN §2).
//   X[k] = Σ_{t=0}^{n-1} x[t] · exp(−2πi·k·t/n),  k = 0 … n/2   (no scaling)
#include <complex>
#include <vector>

namespace gesturegen {

class RealFft {
 public:
  // n: a power of two ≥ 4. Twiddles and the bit-reversal table are computed once here.
  explicit RealFft(int n);

  int size() const { return n_; }
  int bins() const { return n_ / 2 + 1; }

  // signal: size() values; spectrum: resized to bins(). Uses a scratch buffer of the instance:
  // one instance per thread.
  void forward(const double* signal, std::vector<std::complex<double>>& spectrum) const;

 private:
  int n_;
  int half_;                                  // the complex FFT's length, n/2
  std::vector<int> bit_reversed_;             // half_ entries
  std::vector<std::complex<double>> twiddle_;  // exp(−2πi·k/n), k = 0 … n/2
  mutable std::vector<std::complex<double>> work_;
};

}  // namespace gesturegen
