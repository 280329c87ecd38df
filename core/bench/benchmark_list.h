#pragma once
// The benchmarks of `gesturegen bench` as a table: one entry per section, one file each
// (bench_<name>.cpp). Each returns its own part of the report (its top-level keys, documented in
// benchmarks.h) and reads nothing another section measured, so any subset runs alone, in any
// order; run_benchmarks runs the chosen ones in the table's order. The names are
// kBenchmarkSections (benchmarks.h), which the CLI offers without loading libtorch.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/bench/benchmarks.h"

namespace gesturegen {

struct Benchmark {
  const char* name;
  nlohmann::json (*run)(const BenchOptions&);
};

// In kBenchmarkSections' order, one entry for each of its names.
const std::vector<Benchmark>& benchmark_list();

nlohmann::json bench_gemm(const BenchOptions& options);
nlohmann::json bench_generator(const BenchOptions& options);
nlohmann::json bench_startup(const BenchOptions& options);
nlohmann::json bench_lookup(const BenchOptions& options);
nlohmann::json bench_long_form(const BenchOptions& options);
nlohmann::json bench_text_features(const BenchOptions& options);
nlohmann::json bench_end_to_end(const BenchOptions& options);
nlohmann::json bench_dictionary(const BenchOptions& options);

// Segments per second of a preset's generator (assets/configs/PRESET.json, initial weights) at
// `batch` on options.device, and its FLOPs per call (bench_generator.cpp; text_features times
// the UNet generator beside the featurisers with it).
struct GeneratorSpeed {
  std::string backbone;  // the report's key: "unet", "ast", "mixed"
  double segments_per_s = 0, flops_per_call = 0;
  int64_t generator_parameters = 0;
};
GeneratorSpeed generator_speed(const std::string& preset, int64_t batch, const BenchOptions& options);

}  // namespace gesturegen
