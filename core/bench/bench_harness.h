#pragma once
// What every benchmark of `gesturegen bench` times with (torch-free): repeated calls until a
// minimum time has passed, two ways of doing one job timed in alternation, child processes, a
// scratch folder, progress lines, and a speech-like test signal.
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/audio/audio_io.h"
#include "core/bench/benchmarks.h"

namespace gesturegen {

using BenchClock = std::chrono::steady_clock;

double seconds_since(BenchClock::time_point start);

// Seconds per call: one warm-up call, then calls until min_seconds have passed (at least 3).
double seconds_per_call(const std::function<void()>& call, double min_seconds);

double median(std::vector<double> values);

// Two ways of doing one job, timed in alternation (a, b, a, b, …) after one warm-up call of
// each, for at least 5 rounds and min_seconds: both see the same state of the machine, so a
// load that comes and goes (another process, the CPU's clock) moves both alike. Medians per
// call, and the median of the rounds' a/b ratios.
struct PairedSeconds {
  double a_s, b_s, ratio;
  int rounds;
};
PairedSeconds paired_seconds_per_call(const std::function<void()>& a, const std::function<void()>& b,
                                      double min_seconds);

// "bench: LINE" on options.progress, when set.
void say(const BenchOptions& options, const std::string& line);

// Runs `args` as a child process (core/common/child_process.h), its stdout into `stdout_path`
// (empty: discarded, so it never mixes into `bench --json`; its stderr stays ours); returns the
// wall seconds from start to exit. Throws when the child fails.
double run_child(const std::vector<std::string>& args, const std::filesystem::path& stdout_path = {});

// $TMPDIR/gesturegen-bench-PID, created; the caller removes it.
std::filesystem::path scratch_folder();

// `seconds` of a speech-like test signal: a voiced buzz (110–180 Hz pitch, harmonics) switched
// on and off at syllable and phrase rates, so the model sees words and pauses. Deterministic.
MonoAudio speech_like_signal(double seconds);

}  // namespace gesturegen
