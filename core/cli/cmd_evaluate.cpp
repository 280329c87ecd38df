// gesturegen evaluate: a model's e_syn / e_absdiv / e_div, FGD and joint MAE on a dataset split
// (the numbers of the paper's Tables 2 and 3), the jitter ratio and — where the clips carry
// gesture provenance — the semantic error, as a JSON report. With --corpus instead of --data it
// generates every clip of a corpus folder long-form, as `gesturegen generate` does.
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/device_option.h"
#include "core/cli/exit_codes.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/evaluate/corpus_evaluation.h"
#include "core/generate/clip_generation.h"
#include "core/networks/networks_library.h"
#include "core/train/evaluation.h"

namespace gesturegen::cli {

namespace {
std::vector<Split> parse_splits(const std::string& name) {
  if (name == "train") return {Split::Train};
  if (name == "val") return {Split::Val};
  if (name == "test") return {Split::Test};
  if (name == "all") return {Split::Train, Split::Val, Split::Test};
  throw InputError("arguments", "--split", "is '" + name + "'; use train, val, test or all");
}

MemoryReadout parse_memory(const std::string& name) {
  if (name == "normal") return MemoryReadout::Normal;
  if (name == "shuffled") return MemoryReadout::Shuffled;
  if (name == "zeroed") return MemoryReadout::Zeroed;
  throw InputError("arguments", "--memory", "is '" + name + "'; use normal, shuffled or zeroed");
}

std::string number_or_na(const nlohmann::json& value, const char* format) {
  return value.is_null() ? std::string("n/a") : fmt::format(fmt::runtime(format), value.get<double>());
}

void print_quality(const nlohmann::json& report) {
  fmt::print("jitter ratio (e_absdiv at 90°, generated / ground truth) {}\n",
             number_or_na(report["jitter_ratio"], "{:.3f}"));
  if (!report.contains("semantic")) {
    fmt::print("semantic error: n/a (the clips carry no gesture provenance)\n");
    return;
  }
  const auto& s = report["semantic"];
  fmt::print("semantic error {:.2f}° over {} hold windows; mean pose held still {:.2f}°; ratio {:.3f}\n",
             s["error_deg"].get<double>(), s["windows"].get<int>(), s["mean_pose_error_deg"].get<double>(),
             s["ratio"].get<double>());
  for (const auto& [name, c] : s["classes"].items())
    fmt::print("  {:<12} {:6.2f}° (mean pose {:6.2f}°, ratio {:.3f}, {} windows)\n", name, c["error_deg"].get<double>(),
               c["mean_pose_error_deg"].get<double>(), c["ratio"].get<double>(), c["windows"].get<int>());
}

void print_summary(const nlohmann::json& report) {
  const auto& g = report["generated"];
  if (report.contains("segments"))
    fmt::print("{} segments in {:.2f} s ({:.0f} segments/s), memory {}\n", report["segments"].get<int64_t>(),
               report["seconds"].get<double>(), report["segments_per_s"].get<double>(),
               report["memory"].get<std::string>());
  else
    fmt::print("{} clips ({} frames) generated long-form in {:.2f} s, memory {}\n", report["clips"].get<int>(),
               report["frames"].get<int64_t>(), report["seconds"].get<double>(), report["memory"].get<std::string>());
  if (report.contains("fgd"))
    fmt::print("e_syn {:.5f}   FGD {}   joint MAE {:.5f}\n", g["e_syn"].get<double>(),
               number_or_na(report["fgd"], "{:.4f}"), report["joint_mae"].get<double>());
  else
    fmt::print("e_syn {:.5f}\n", g["e_syn"].get<double>());
  for (const auto& [threshold, absdiv] : g["e_absdiv"].items()) {
    const auto& div = g["e_div"][threshold];
    fmt::print("δ = {:>4}°  e_absdiv {:.5f} (ground truth {:.5f})  e_div {}\n", threshold, absdiv.get<double>(),
               report["ground_truth"]["e_absdiv"][threshold].get<double>(),
               div.is_null() ? std::string("undefined (e_syn = 0)") : fmt::format("{:.3f}", div.get<double>()));
  }
  print_quality(report);
}
}  // namespace

void add_evaluate_command(CLI::App& app) {
  struct Options {
    std::string model, data, corpus, split = "test", out, save_clips, feature_model, memory = "normal", provenance,
        device = "cpu";
    std::vector<double> thresholds;
    int64_t batch_size = 64;
    int max_clips = 0;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "evaluate",
      "Evaluate a model. --data: every segment of a dataset split generated with its first 4 ground-truth\n"
      "frames as the seed, scored against the ground truth (e_syn, e_absdiv, e_div per threshold, FGD, joint MAE,\n"
      "jitter ratio, semantic error where the clips carry gesture provenance). --corpus: every clip of a corpus\n"
      "folder generated long-form from its WAV and transcript, as gesturegen generate does, and scored whole");
  sub->add_option("--model", options->model, "Model file (default: the bundled demo model)");
  // --data and --corpus exclude each other; the callback refuses both or neither as bad input
  // (exit 2, like every other argument error of evaluate), not as a CLI11 usage error.
  sub->add_option("--data", options->data, "Dataset folder (gesturegen dataset build)");
  sub->add_option("--corpus", options->corpus,
                  "Corpus folder (gesturegen corpus synth, or any dataset source form): long-form");
  // The options only one mode reads; the other refuses them (a silently ignored option gives a
  // report the user did not ask for).
  CLI::Option* split = sub->add_option("--split", options->split, "train, val, test (default) or all (--data)");
  sub->add_option("--threshold", options->thresholds, "Angle threshold δ in degrees; repeat for several (default 90 and 120)");
  sub->add_option("--out", options->out, "Report to write (JSON)")->required();
  sub->add_option("--save-clips", options->save_clips,
                  "Folder for the clips: SPLIT-INDEX.generated/.reference.clip.json per segment (--data),\n"
                  "NAME.generated.clip.json per clip (--corpus)");
  CLI::Option* feature_model = sub->add_option("--feature-model", options->feature_model,
                  "Model whose pose autoencoder gives FGD's features (default: the evaluated model's own); "
                  "use one model for every system you compare (--data)");
  CLI::Option* batch_size =
      sub->add_option("--batch-size", options->batch_size, "Segments per forward pass (default 64) (--data)")
          ->check(CLI::PositiveNumber);
  sub->add_option("--memory", options->memory,
                  "normal (default), shuffled (each segment (--data) or long-form unit (--corpus) gets the value\n"
                  "retrieved for one of another clip) or zeroed (a zero value): does the generator use the dictionary?");
  CLI::Option* provenance = sub->add_option(
      "--provenance", options->provenance,
      "Folder of the clips' NAME.clip.json with gesture provenance (default: the dataset's source folder) (--data)");
  CLI::Option* max_clips = sub->add_option("--max-clips", options->max_clips, "Only the first N clips of the corpus (--corpus)");
  add_device_option(sub, options->device);
#if defined(GESTUREGEN_HAVE_MODEL)
  sub->callback([options, split, feature_model, batch_size, provenance, max_clips] {
    if (options->data.empty() == options->corpus.empty())
      throw InputError("arguments", "--data/--corpus", "give exactly one: a dataset folder or a corpus folder");
    const char* mode = options->corpus.empty() ? "--data" : "--corpus";
    const std::vector<CLI::Option*> unused = options->corpus.empty() ? std::vector<CLI::Option*>{max_clips}
                                                                     : std::vector<CLI::Option*>{split, feature_model, batch_size, provenance};
    for (const CLI::Option* option : unused)
      if (option->count() > 0)
        throw InputError("arguments", option->get_name(), std::string("is not read by ") + mode + " evaluation; leave it out");
    const std::filesystem::path model = options->model.empty() ? default_model_path() : std::filesystem::path(options->model);
    nlohmann::json report;
    if (!options->corpus.empty()) {
      CorpusEvaluationOptions evaluation;
      if (!options->thresholds.empty()) evaluation.thresholds_deg = options->thresholds;
      evaluation.save_clips = options->save_clips;
      evaluation.max_clips = options->max_clips;
      evaluation.device = options->device;
      evaluation.memory = parse_memory(options->memory);
      report = networks().corpus_evaluation_to_json(networks().evaluate_corpus(model, options->corpus, evaluation));
      report["corpus"] = options->corpus;
    } else {
      EvaluationOptions evaluation;
      evaluation.splits = parse_splits(options->split);
      if (!options->thresholds.empty()) evaluation.thresholds_deg = options->thresholds;
      evaluation.batch_size = options->batch_size;
      evaluation.save_clips = options->save_clips;
      evaluation.feature_model = options->feature_model;
      evaluation.memory = parse_memory(options->memory);
      evaluation.provenance_folder = options->provenance;
      evaluation.device = options->device;
      auto data = Dataset::open(options->data);
      report = networks().evaluation_to_json(networks().evaluate_model_file(model, *data, options->data, evaluation));
      report["data"] = options->data;
      report["split"] = options->split;
      if (!options->feature_model.empty()) report["feature_model"] = options->feature_model;
    }
    report["model"] = model.string();
    write_text_atomically(options->out, report.dump(2) + "\n");
    print_summary(report);
    fmt::print("report: {}\n", options->out);
  });
#else
  sub->callback([] { throw PendingCommand("evaluate", "this gesturegen was built without libtorch; nothing was done"); });
#endif
}

}  // namespace gesturegen::cli
