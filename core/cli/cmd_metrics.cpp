// gesturegen metrics: the paper's e_syn / e_absdiv / e_div between two clips.
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/common/input_error.h"
#include "core/data/clip.h"
#include "core/metrics/diversity_metrics.h"

namespace gesturegen::cli {

void add_metrics_command(CLI::App& app) {
  struct Options {
    std::string generated, reference;
    std::vector<double> thresholds;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "metrics", "e_syn, e_absdiv and e_div (paper §4.1) of a generated clip against a reference");
  sub->add_option("--generated", options->generated, "Generated clip (.clip.json)")->required();
  sub->add_option("--reference", options->reference, "Reference (ground-truth) clip of equal length")->required();
  sub->add_option("--threshold", options->thresholds,
                  "Angle threshold δ in degrees; repeat for several (default 90 and 120)");
  sub->add_flag("--json", options->json, "Print one JSON object instead of a table");
  sub->callback([options] {
    const Clip generated = read_clip(options->generated);
    const Clip reference = read_clip(options->reference);
    if (generated.frame_count() != reference.frame_count())
      throw InputError(options->generated, "dir_vecs",
                       fmt::format("has {} frames but the reference {} has {}; lengths must be equal",
                                   generated.frame_count(), options->reference, reference.frame_count()));
    if (generated.fps != reference.fps)
      throw InputError(options->generated, "fps",
                       fmt::format("is {} but the reference has {}", generated.fps, reference.fps));
    // Both clips must be in the same frame for velocities to compare; magnitudes and angles are
    // the same in either frame, so converting the generated clip is enough.
    const PoseSequence generated_vecs = convert_frame(generated.dir_vecs, generated.frame, reference.frame);
    const std::vector<double> thresholds =
        options->thresholds.empty() ? std::vector<double>{90.0, 120.0} : options->thresholds;
    const DiversityReport report = diversity_metrics(generated_vecs, reference.dir_vecs, thresholds);
    if (options->json) {
      nlohmann::json document = to_json(report);
      document.erase("segments");
      fmt::print("{}\n", document.dump());
      return;
    }
    fmt::print("frames    {}\ne_syn     {:.6f}\n", generated.frame_count(), report.e_syn);
    for (const auto& [threshold, absdiv] : report.e_absdiv) {
      const auto& div = report.e_div.at(threshold);
      fmt::print("δ = {:>5}°  e_absdiv {:.6f}  e_div {}\n", threshold_key(threshold), absdiv,
                 div ? fmt::format("{:.6f}", *div) : std::string("undefined (e_syn = 0)"));
    }
  });
}

}  // namespace gesturegen::cli
