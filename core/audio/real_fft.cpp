#include "core/audio/real_fft.h"

#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

#include <fftw3.h>

namespace gesturegen {

namespace {
// FFTW's planner is not thread-safe (its executor is): plans are made and destroyed under one lock.
std::mutex& planner_mutex() {
  static std::mutex mutex;
  return mutex;
}
}  // namespace

RealFft::RealFft(int n) : n_(n), input_(nullptr), output_(nullptr), plan_(nullptr) {
  if (n < 2) throw std::invalid_argument("RealFft: size must be at least 2");
  input_ = fftw_alloc_real(size_t(n));
  fftw_complex* output = fftw_alloc_complex(size_t(bins()));
  output_ = output;
  if (input_ && output) {
    std::lock_guard<std::mutex> lock(planner_mutex());
    plan_ = fftw_plan_dft_r2c_1d(n, input_, output, FFTW_ESTIMATE);
  }
  if (!plan_) {
    fftw_free(input_);
    fftw_free(output_);
    throw std::runtime_error("RealFft: FFTW could not plan a " + std::to_string(n) + "-point transform");
  }
}

RealFft::~RealFft() {
  {
    std::lock_guard<std::mutex> lock(planner_mutex());
    fftw_destroy_plan(static_cast<fftw_plan>(plan_));
  }
  fftw_free(input_);
  fftw_free(output_);
}

void RealFft::forward(const double* signal, std::vector<std::complex<double>>& spectrum) const {
  std::memcpy(input_, signal, sizeof(double) * size_t(n_));
  fftw_execute(static_cast<fftw_plan>(plan_));
  // fftw_complex is double[2], laid out as std::complex<double> is.
  spectrum.resize(size_t(bins()));
  std::memcpy(spectrum.data(), output_, sizeof(fftw_complex) * size_t(bins()));
}

}  // namespace gesturegen
