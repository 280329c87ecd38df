// gesturegen evaluate: a model's e_syn / e_absdiv / e_div, FGD and joint MAE on a dataset split
// (the numbers of the paper's Tables 2 and 3), as a JSON report.
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/exit_codes.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/generate/clip_generation.h"
#include "core/train/evaluation.h"
#include "core/networks/networks_library.h"

namespace gesturegen::cli {

namespace {
std::vector<Split> parse_splits(const std::string& name) {
  if (name == "train") return {Split::Train};
  if (name == "val") return {Split::Val};
  if (name == "test") return {Split::Test};
  if (name == "all") return {Split::Train, Split::Val, Split::Test};
  throw InputError("arguments", "--split", "is '" + name + "'; use train, val, test or all");
}

void print_summary(const nlohmann::json& report) {
  const auto& g = report["generated"];
  fmt::print("{} segments in {:.2f} s ({:.0f} segments/s)\n", report["segments"].get<int64_t>(),
             report["seconds"].get<double>(), report["segments_per_s"].get<double>());
  fmt::print("e_syn {:.5f}   FGD {}   joint MAE {:.5f}\n", g["e_syn"].get<double>(),
             report["fgd"].is_null() ? std::string("n/a") : fmt::format("{:.4f}", report["fgd"].get<double>()),
             report["joint_mae"].get<double>());
  for (const auto& [threshold, absdiv] : g["e_absdiv"].items()) {
    const auto& div = g["e_div"][threshold];
    fmt::print("δ = {:>4}°  e_absdiv {:.5f} (ground truth {:.5f})  e_div {}\n", threshold, absdiv.get<double>(),
               report["ground_truth"]["e_absdiv"][threshold].get<double>(),
               div.is_null() ? std::string("undefined (e_syn = 0)") : fmt::format("{:.3f}", div.get<double>()));
  }
}
}  // namespace

void add_evaluate_command(CLI::App& app) {
  struct Options {
    std::string model, data, split = "test", out, save_clips, feature_model;
    std::vector<double> thresholds;
    int64_t batch_size = 64;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "evaluate",
      "Evaluate a model on a dataset split: every segment generated with its first 4 ground-truth frames as the\n"
      "seed, scored against the ground truth (e_syn, e_absdiv, e_div per threshold, FGD, joint MAE)");
  sub->add_option("--model", options->model, "Model file (default: the bundled demo model)");
  sub->add_option("--data", options->data, "Dataset folder (gesturegen dataset build)")->required();
  sub->add_option("--split", options->split, "train, val, test (default) or all");
  sub->add_option("--threshold", options->thresholds, "Angle threshold δ in degrees; repeat for several (default 90 and 120)");
  sub->add_option("--out", options->out, "Report to write (JSON)")->required();
  sub->add_option("--save-clips", options->save_clips,
                  "Folder for one SPLIT-INDEX.generated.clip.json and .reference.clip.json per segment");
  sub->add_option("--feature-model", options->feature_model,
                  "Model whose pose autoencoder gives FGD's features (default: the evaluated model's own); "
                  "use one model for every system you compare");
  sub->add_option("--batch-size", options->batch_size, "Segments per forward pass (default 64)")->check(CLI::PositiveNumber);
#if defined(GESTUREGEN_HAVE_MODEL)
  sub->callback([options] {
    EvaluationOptions evaluation;
    evaluation.splits = parse_splits(options->split);
    if (!options->thresholds.empty()) evaluation.thresholds_deg = options->thresholds;
    evaluation.batch_size = options->batch_size;
    evaluation.save_clips = options->save_clips;
    evaluation.feature_model = options->feature_model;
    const std::filesystem::path model = options->model.empty() ? networks().default_model_path() : std::filesystem::path(options->model);
    auto data = Dataset::open(options->data);
    nlohmann::json report = networks().evaluation_to_json(networks().evaluate_model_file(model, *data, options->data, evaluation));
    report["model"] = model.string();
    report["data"] = options->data;
    report["split"] = options->split;
    if (!options->feature_model.empty()) report["feature_model"] = options->feature_model;
    write_text_atomically(options->out, report.dump(2) + "\n");
    print_summary(report);
    fmt::print("report: {}\n", options->out);
  });
#else
  sub->callback([] { throw PendingCommand("evaluate", "this gesturegen was built without libtorch; nothing was done"); });
#endif
}

}  // namespace gesturegen::cli
