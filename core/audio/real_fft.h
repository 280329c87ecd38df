#pragma once
// The discrete Fourier transform of a real signal, by FFTW's real-to-complex transform (Debian's
// libfftw3): the n/2 + 1 non-negative-frequency bins,
//   X[k] = Σ_{t=0}^{n-1} x[t] · exp(−2πi·k·t/n),  k = 0 … n/2   (no scaling).
// The log-Mel front end runs one per 32 ms of speech (1,875 for a minute): with the radix-2 loop
// this replaced, the FFT was nearly all of log_mel()'s 80 ms for 60 s of speech; with FFTW the
// whole of log_mel() takes 14 ms.
#include <complex>
#include <vector>

namespace gesturegen {

class RealFft {
 public:
  // n ≥ 2, any length (the front end uses 1024). Plans with FFTW_ESTIMATE, which picks the same
  // algorithm on every run, so a spectrum is the same bit for bit from run to run.
  explicit RealFft(int n);
  ~RealFft();
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  int size() const { return n_; }
  int bins() const { return n_ / 2 + 1; }

  // signal: size() values; spectrum: resized to bins(). Runs on buffers of the instance:
  // one instance per thread.
  void forward(const double* signal, std::vector<std::complex<double>>& spectrum) const;

 private:
  int n_;
  double* input_;   // fftw_malloc'd, n_ values (FFTW's SIMD code wants its alignment)
  void* output_;    // fftw_complex[bins()]
  void* plan_;      // fftw_plan
};

}  // namespace gesturegen
