// gesturegen dataset build / info: training datasets from the synthetic corpus, BVH + WAV +
// transcript folders, or a TED Gesture export (docs/datasets.md).
#include <atomic>
#include <chrono>
#include <csignal>

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/data/dataset.h"
#include "core/data/dataset_build.h"

namespace gesturegen::cli {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted = true; }

uint64_t folder_bytes(const std::filesystem::path& folder) {
  uint64_t bytes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.is_regular_file()) bytes += entry.file_size();
  return bytes;
}

void print_info(const std::filesystem::path& folder) {
  const auto dataset = Dataset::open(folder);
  const nlohmann::json& m = dataset->manifest();
  fmt::print("dataset   {}\nsource    {} ({})\n", folder.string(), m["source"]["folder"].get<std::string>(),
             m["source"]["format"].get<std::string>());
  fmt::print("segments  {} of {} frames at {} fps, stride {}\n", m["segments"].get<int64_t>(), kSegmentFrames,
             m["fps"].get<int>(), m["stride"].get<int>());
  for (const char* split : {"train", "val", "test"}) {
    const auto& s = m["splits"][split];
    fmt::print("  {:<6} {:>7} segments  {:>4} clips  {:>8} frames  {:.3f} h\n", split, s["segments"].get<int64_t>(),
               s["clips"].get<int>(), s["frames"].get<int64_t>(), s["frames"].get<int64_t>() / 15.0 / 3600.0);
  }
  fmt::print("frames    {} ({:.3f} hours)\nspeakers  {}\nvocabulary {} words\n", m["frames"].get<int64_t>(),
             m["hours"].get<double>(), dataset->speaker_count(), dataset->vocabulary().size() - 1);
  const auto& f = m["filters"];
  fmt::print("filters   {} segments cut; dropped: too few words {}, static {}, spine tilted {}, wrists frozen {}; kept {}\n",
             f["segments"].get<int64_t>(), f["too_few_words"].get<int64_t>(), f["static"].get<int64_t>(),
             f["spine_tilted"].get<int64_t>(), f["wrists_frozen"].get<int64_t>(), f["kept"].get<int64_t>());
  fmt::print("size      {:.1f} MB\n", folder_bytes(folder) / 1e6);
}

}  // namespace

void add_dataset_command(CLI::App& app) {
  CLI::App* dataset = app.add_subcommand("dataset", "Build and inspect training datasets");
  dataset->require_subcommand(1);

  auto options = std::make_shared<DatasetBuildOptions>();
  auto source = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  CLI::App* build = dataset->add_subcommand(
      "build",
      "Cut clips into 34-frame segments (stride 10), apply the TED filters, slice log-Mel, "
      "words and text features, split by clip, and write a memory-mapped dataset. Built under a "
      "temporary name and renamed at the end: Ctrl-C leaves nothing half-written.");
  build->add_option("--source", *source, "Source folder (synthetic corpus, BVH+WAV+transcripts, TED export)")->required();
  build->add_option("--out", *out, "Dataset folder to write (replaced when complete)")->required();
  build->add_option("--format", options->format, "auto (default), synth, bvh-wav or ted-export");
  build->add_option("--val", options->val_fraction, "Fraction of clips for validation (default 0.1)");
  build->add_option("--test", options->test_fraction, "Fraction of clips for test (default 0.1)");
  build->add_option("--seed", options->seed, "Seed of the split (default 1)");
  build->callback([options, source, out] {
    options->source = *source;
    options->out = *out;
    const auto start = std::chrono::steady_clock::now();
    options->progress = [](int done, int total, const std::string& name) {
      fmt::print(stderr, "\rdataset: {}/{} clips ({})        ", done, total, name);
      if (done == total) fmt::print(stderr, "\n");
    };
    g_interrupted = false;
    auto previous = std::signal(SIGINT, on_interrupt);
    auto previous_term = std::signal(SIGTERM, on_interrupt);
    options->interrupted = [] { return g_interrupted.load(); };
    try {
      build_dataset(*options);
    } catch (...) {
      std::signal(SIGINT, previous);
      std::signal(SIGTERM, previous_term);
      throw;
    }
    std::signal(SIGINT, previous);
    std::signal(SIGTERM, previous_term);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fmt::print(stderr, "dataset: built {} in {:.1f} s\n", *out, seconds);
    print_info(*out);
  });

  auto info_folder = std::make_shared<std::string>();
  CLI::App* info = dataset->add_subcommand("info", "Counts per split, frames, hours, speakers and filter statistics of a dataset");
  info->add_option("dataset", *info_folder, "Dataset folder")->required();
  info->callback([info_folder] { print_info(*info_folder); });
}

}  // namespace gesturegen::cli
