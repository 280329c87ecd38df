// gesturegen bench: the generator's speed on this machine (core/bench/benchmarks.h), as a
// table or one JSON object. Numbers go in notes and docs, never in timed tests.
#include <iostream>

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/device_option.h"
#include "core/cli/exit_codes.h"
#include "core/bench/benchmarks.h"  // torch-free: the section names are needed in every build
#include "core/common/atomic_file.h"

#if defined(GESTUREGEN_HAVE_MODEL)
#include "core/networks/networks_library.h"
#endif

namespace gesturegen::cli {

namespace {

std::string section_list() {
  std::string list;
  for (const char* name : kBenchmarkSections) list += (list.empty() ? "" : ", ") + std::string(name);
  return list;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  struct Options {
    bool json = false, quick = false, skip_million_lookup = false, load_networks_only = false;
    std::string model, out, device = "cpu";
    std::vector<std::string> only;
    double min_seconds = 1.0;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "bench",
      "Benchmarks: GEMM GFLOP/s, segments/s of each backbone at batch 1 and 64 with the generator's GFLOP/s,\n"
      "dictionary lookup per query at 10 k / 199,384 / 1 M slots, text featurisation per 2 s unit (hashed, MiniLM),\n"
      "and end-to-end generate on 60 s of speech");
  sub->add_flag("--json", options->json, "Print one JSON object (progress goes to stderr)");
  sub->add_option("--out", options->out, "Also write the JSON report to this file");
  sub->add_option("--model", options->model, "Model for the end-to-end run (default: the bundled demo model)");
  sub->add_option("--min-seconds", options->min_seconds, "Repeat each measurement for at least this long (default 1)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--quick", options->quick, "Smaller sizes, no 1 M-slot lookup: a smoke run, not numbers to report");
  sub->add_flag("--skip-1m-lookup", options->skip_million_lookup,
                "Leave out the 1 M-slot lookup (its index build takes over 10 minutes on 2 cores)");
  sub->add_option("--only", options->only,
                  "Run only these sections, comma-separated: " + section_list() + " (the report has only their keys)")
      ->delimiter(',')
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(kBenchmarkSections), std::end(kBenchmarkSections))));
  add_device_option(sub, options->device)->description(
      "Where the generator section runs: cpu (default), cuda or cuda:N (needs a libtorch built with CUDA)");
  // For bench's own start-up measurement: open the networks library, print the seconds it took.
  sub->add_flag("--load-networks-only", options->load_networks_only)->group("");
#if defined(GESTUREGEN_HAVE_MODEL)
  sub->callback([options] {
    if (options->load_networks_only) {
      networks();
      fmt::print("{:.6f}\n", networks_load_seconds());
      return;
    }
    BenchOptions bench;
    bench.executable = std::filesystem::read_symlink("/proc/self/exe");
    bench.model = options->model;
    bench.min_seconds = options->min_seconds;
    bench.quick = options->quick;
    bench.skip_million_lookup = options->skip_million_lookup;
    bench.only = options->only;
    bench.device = options->device;
    bench.progress = options->json ? &std::cerr : &std::cout;
    const nlohmann::json report = networks().run_benchmarks(bench);
    if (!options->out.empty()) write_text_atomically(options->out, report.dump(2) + "\n");
    if (options->json) fmt::print("{}\n", report.dump(2));
  });
#else
  sub->callback([] { throw PendingCommand("bench", "this gesturegen was built without libtorch; nothing was done"); });
#endif
}

}  // namespace gesturegen::cli
