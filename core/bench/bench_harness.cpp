#include "core/bench/bench_harness.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "core/common/child_process.h"

namespace gesturegen {

double seconds_since(BenchClock::time_point start) { return std::chrono::duration<double>(BenchClock::now() - start).count(); }

double seconds_per_call(const std::function<void()>& call, double min_seconds) {
  call();
  int calls = 0;
  const auto start = BenchClock::now();
  do {
    call();
    ++calls;
  } while (calls < 3 || seconds_since(start) < min_seconds);
  return seconds_since(start) / calls;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

PairedSeconds paired_seconds_per_call(const std::function<void()>& a, const std::function<void()>& b,
                                      double min_seconds) {
  a();
  b();
  std::vector<double> a_s, b_s, ratios;
  const auto start = BenchClock::now();
  do {
    auto t = BenchClock::now();
    a();
    a_s.push_back(seconds_since(t));
    t = BenchClock::now();
    b();
    b_s.push_back(seconds_since(t));
    ratios.push_back(a_s.back() / b_s.back());
  } while (a_s.size() < 5 || seconds_since(start) < min_seconds);
  return {median(a_s), median(b_s), median(ratios), int(a_s.size())};
}

void say(const BenchOptions& options, const std::string& line) {
  if (options.progress) *options.progress << "bench: " << line << "\n" << std::flush;
}

double run_child(const std::vector<std::string>& args, const std::filesystem::path& stdout_path) {
  ChildProcessOptions process;
  process.stdout_to = stdout_path.empty() ? ChildOutput::discard() : ChildOutput::to_file(stdout_path);
  const auto start = BenchClock::now();
  const ChildResult result = run_child_process(args, process);
  const double wall = seconds_since(start);
  if (!result.succeeded())
    throw std::runtime_error("bench: the child process `" + args[0] + " " + (args.size() > 1 ? args[1] : "") +
                             " …` " + result.describe());
  return wall;
}

std::filesystem::path scratch_folder() {
  const auto folder = std::filesystem::temp_directory_path() / ("gesturegen-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  return folder;
}

MonoAudio speech_like_signal(double seconds) {
  MonoAudio audio;
  audio.samples.resize(size_t(seconds * kModelSampleRate));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double phase = 0, envelope = 0, target = 0;
  for (size_t i = 0; i < audio.samples.size(); ++i) {
    const double t = double(i) / kModelSampleRate;
    if (i % 3200 == 0) target = (std::fmod(t, 4.0) < 3.2 && uniform(rng) < 0.8) ? 1.0 : 0.0;  // 0.2 s syllables, pauses
    envelope += (target - envelope) * 0.002;
    phase += 2 * M_PI * (140 + 40 * std::sin(2 * M_PI * 0.3 * t)) / kModelSampleRate;
    double buzz = 0;
    for (int h = 1; h <= 8; ++h) buzz += std::sin(h * phase) / h;
    audio.samples[i] = float(0.3 * envelope * buzz + 0.002 * (uniform(rng) - 0.5));
  }
  return audio;
}

}  // namespace gesturegen
