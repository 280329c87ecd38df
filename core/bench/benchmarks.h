#pragma once
// `gesturegen bench`: how fast the generator runs on this machine (DESIGN §9: speed is measured
// and reported, never asserted in a test). Torch-free header for the CLI.
//   gemm            a square float GEMM's GFLOP/s: what this machine's BLAS can do
//   segments_per_s  each backbone's preset (UNet, AST, Mixed; dynamic memory) generating
//                   34-frame segments at batch 1 and 64, beside the generator's FLOPs per
//                   segment and the GFLOP/s it achieves (flop_counter.h); the same on the
//                   torch-free runtime (runtime_segments_per_s, runtime_gflop_per_s)
//   startup         a torch-free subcommand's start-up (`gesturegen metrics`, `--help`: process
//                   start to exit) beside the time a fresh process takes to open the networks
//                   library, i.e. to load libtorch (core/networks/networks_library.h)
//   lookup          the dictionary's k-NN read per query at 10 k, 199,384 (TED's training set)
//                   and 1 M slots, batch 1 and 64 (the query encoder included), by exact search
//                   and through the ANN index (dictionary_index.h), with the index's build time,
//                   memory, recall@k and first-neighbour agreement against exact search
//   long_form       in-process generation of 60 s of speech (warm), the sequential schedule
//                   beside the batched one, and whether their clips agree (kScheduleTolerance)
//   text_features   featurising a 2 s unit's words, hashed and MiniLM (when its weights are
//                   installed), one unit at a time and 64 at once, ms per unit, beside the UNet
//                   generator's ms per unit (timed by this section itself)
//   end_to_end      `gesturegen generate` on 60 s of speech in a child process: process start
//                   to clip on disk, and the real-time factor (speech seconds per wall second)
//   dictionary      in-process generation of 60 s of speech with a transcript (warm), without a
//                   gesture dictionary and with one of 100 entries, timed in alternation
// Weights are the presets' initial ones (speed does not depend on trained values); the
// end-to-end run uses the model a plain `generate` would (the bundled demo model).
#include <filesystem>
#include <string>
#include <vector>
#include <ostream>

#include <nlohmann/json.hpp>

namespace gesturegen {

// The sections, in the order they run and report (core/bench/benchmark_list.h runs them).
inline constexpr const char* kBenchmarkSections[] = {"gemm",      "generator",     "startup",   "lookup",
                                                     "long_form", "text_features", "end_to_end", "dictionary"};

struct BenchOptions {
  std::filesystem::path executable;   // this gesturegen, for the end-to-end child process
  std::filesystem::path model;        // end-to-end model (empty: default_model_path())
  double min_seconds = 1.0;           // each measurement repeats until it took this long
  bool quick = false;                 // smaller sizes (1 M lookup skipped): a smoke run
  bool skip_million_lookup = false;   // leave out the 1 M-slot lookup (its index build alone takes
                                      // over 10 minutes on a 2-core machine)
  // Sections to run, by name (kBenchmarkSections; empty: all). Each runs alone: none reads
  // another's numbers.
  std::vector<std::string> only;
  std::ostream* progress = nullptr;
  std::string device = "cpu";         // where the "generator" section runs (compute_device.h)
};

nlohmann::json run_benchmarks(const BenchOptions& options);

}  // namespace gesturegen
