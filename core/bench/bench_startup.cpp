#include "core/bench/bench_harness.h"
#include "core/bench/benchmark_list.h"
#include "core/common/atomic_file.h"
#include "core/data/clip.h"
#include "core/skeleton/normalisation.h"

namespace gesturegen {

// bench startup: what a subcommand that needs no network costs from process start to exit (`metrics`
// on two short clips, and `--help`), beside what opening the networks library — libtorch's load
// and initialisation — costs inside a fresh process (`bench --load-networks-only` times its own
// networks() call). Medians of 5 runs each.
nlohmann::json bench_startup(const BenchOptions& options) {
  constexpr int kRuns = 5;
  const auto folder = scratch_folder();
  const auto clip = folder / "still.clip.json", probe = folder / "probe.txt";
  Clip still;
  still.fps = 15.0;
  still.frame = CoordinateFrame::Dataset;
  still.dir_vecs = add_mean_pose(PoseSequence::Zero(45, ted10::kPoseDims));
  write_clip(clip, still);
  const std::string exe = options.executable.string();
  std::vector<double> metrics, help, load, load_process;
  try {
    for (int run = 0; run < kRuns; ++run) {
      metrics.push_back(run_child({exe, "metrics", "--generated", clip.string(), "--reference", clip.string(), "--json"},
                                  folder / "metrics.json"));
      help.push_back(run_child({exe, "--help"}, folder / "help.txt"));
      load_process.push_back(run_child({exe, "bench", "--load-networks-only"}, probe));
      load.push_back(std::stod(read_whole_file(probe)));
    }
  } catch (...) {
    std::filesystem::remove_all(folder);
    throw;
  }
  std::filesystem::remove_all(folder);
  nlohmann::json out = {{"torch_free_subcommand_s", median(metrics)}, {"help_s", median(help)},
                        {"libtorch_load_s", median(load)}, {"networks_process_s", median(load_process)},
                        {"runs", kRuns}};
  say(options, "startup: `gesturegen metrics` " + std::to_string(median(metrics)) + " s, `--help` " +
                   std::to_string(median(help)) + " s; opening the networks library (libtorch) " +
                   std::to_string(median(load)) + " s");
  return {{"startup", out}};
}

}  // namespace gesturegen
