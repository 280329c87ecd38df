#include "core/bench/benchmarks.h"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include <torch/torch.h>

#include "core/bench/benchmark_list.h"
#include "core/common/input_error.h"

namespace gesturegen {

const std::vector<Benchmark>& benchmark_list() {
  static const std::vector<Benchmark> list = [] {
    std::vector<Benchmark> entries = {{"gemm", &bench_gemm},           {"generator", &bench_generator},
                                      {"startup", &bench_startup},     {"lookup", &bench_lookup},
                                      {"long_form", &bench_long_form}, {"text_features", &bench_text_features},
                                      {"end_to_end", &bench_end_to_end}, {"dictionary", &bench_dictionary}};
    // The CLI offers kBenchmarkSections without loading this library: the two name the same.
    const bool same = entries.size() == std::size(kBenchmarkSections) &&
                      std::equal(entries.begin(), entries.end(), std::begin(kBenchmarkSections),
                                 [](const Benchmark& b, const char* name) { return std::string(b.name) == name; });
    if (!same) throw std::logic_error("bench: benchmark_list() and kBenchmarkSections name different sections");
    return entries;
  }();
  return list;
}

nlohmann::json run_benchmarks(const BenchOptions& options) {
  nlohmann::json report;
  report["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()},
                       {"torch_threads", torch::get_num_threads()}};
  const auto& only = options.only;
  for (const std::string& name : only)
    if (std::none_of(benchmark_list().begin(), benchmark_list().end(),
                     [&](const Benchmark& b) { return name == b.name; }))
      throw InputError("arguments", "--only", "has no section \"" + name + "\"");
  for (const Benchmark& benchmark : benchmark_list()) {
    if (!only.empty() && std::find(only.begin(), only.end(), benchmark.name) == only.end()) continue;
    nlohmann::json part = benchmark.run(options);  // kept: items() only views it
    for (auto& [key, value] : part.items()) {
      if (report.contains(key)) throw std::logic_error(std::string("bench: two sections report ") + key);
      report[key] = std::move(value);
    }
  }
  return report;
}

}  // namespace gesturegen
