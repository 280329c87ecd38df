// gesturegen motion: how human a clip's motion is (arm speed, upper-arm raise, rest, jitter),
// alone or beside a reference clip or BVH compared by distributions (docs/evaluation.md).
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/data/motion_file.h"
#include "core/figure/motion_distribution_plot.h"
#include "core/figure/stick_figure_strip.h"
#include "core/image/png_writer.h"
#include "core/metrics/motion_comparison.h"

namespace gesturegen::cli {

namespace {

struct Options {
  std::string clip, reference, bone_map, out, strip, plot;
  bool json = false;
};

// "talk.clip.json" → "talk", "take.bvh" → "take": a motion's label in the strip and the plot.
std::string motion_label(const std::filesystem::path& path) {
  const std::string stem = clip_stem(path);
  return stem == path.filename().string() ? path.stem().string() : stem;
}

void require_png(const std::string& path, const char* option) {
  if (std::filesystem::path(path).extension() != ".png") throw InputError(path, option, "must end in .png");
}

// The figures of the table, in the order printed, with how each reads: a multiplier for shares
// shown as percentages.
struct TableRow {
  const char* label;
  const char* key;
  double scale;
};
const std::vector<TableRow>& table_rows() {
  static const std::vector<TableRow> rows = {
      {"arm speed (deg/s)", "arm_speed_deg_s", 1},
      {"  left arm (deg/s)", "left_arm_speed_deg_s", 1},
      {"  right arm (deg/s)", "right_arm_speed_deg_s", 1},
      {"  balance left/right", "speed_balance", 1},
      {"upper-arm raise mean (deg)", "raise_mean_deg", 1},
      {"upper-arm raise sd (deg)", "raise_sd_deg", 1},
      {"frames raised > 60 deg (%)", "raised_above_60_share", 100},
      {"frames near rest (%)", "near_rest_share", 100},
      {"jitter e_absdiv 90 deg", "jitter_e_absdiv_90", 1},
  };
  return rows;
}

std::string cell(const nlohmann::json& value, double scale) {
  return value.is_number() ? fmt::format("{:>12.3f}", value.get<double>() * scale) : fmt::format("{:>12}", "-");
}

// report: {"generated": …} alone, or to_json(MotionComparison) with a reference.
void print_table(const nlohmann::json& report) {
  const bool beside = report.contains("reference");
  fmt::print("{:<28}{:>12}{}\n", "", "clip", beside ? fmt::format("{:>12}{:>12}", "reference", "ratio") : "");
  fmt::print("{:<28}{:>12}{}\n", "frames", report["generated"]["frames"].get<int64_t>(),
             beside ? fmt::format("{:>12}", report["reference"]["frames"].get<int64_t>()) : "");
  for (const TableRow& row : table_rows()) {
    std::string line = fmt::format("{:<28}{}", row.label, cell(report["generated"][row.key], row.scale));
    if (beside)
      line += cell(report["reference"][row.key], row.scale) + cell(report["ratios"][row.key], 1);
    fmt::print("{}\n", line);
  }
  if (beside) fmt::print("{:<28}{:>12.4f}\n", "pose Frechet distance", report["pose_frechet_distance"].get<double>());
}

void write_strip(const std::string& out, const std::vector<figure::StripRow>& rows) {
  Eigen::Index shortest = rows.front().poses.rows();
  for (const auto& row : rows) shortest = std::min(shortest, row.poses.rows());
  figure::StripStyle style;
  style.stacked = true;  // every pose overlaid: how far the motion spreads, or collapses
  const image::RgbaImage strip =
      figure::draw_stick_figure_strips(rows, figure::whole_clip_range(static_cast<int>(shortest)), style);
  image::write_png(out, image::flattened(strip, image::srgb8(255, 255, 255)));
}

void run(const Options& options) {
  for (const auto& [path, option] : {std::pair{options.strip, "--strip"}, std::pair{options.plot, "--plot"}})
    if (!path.empty()) require_png(path, option);
  if (!options.bone_map.empty() && options.reference.empty())
    throw InputError("--bonemap", "", "applies to a BVH --reference; none was given");
  const std::optional<BoneMap> bone_map =
      options.bone_map.empty() ? std::nullopt : std::optional<BoneMap>(read_bone_map(options.bone_map));

  const Clip clip = read_clip(options.clip);
  MotionSamples generated;
  generated.add(clip.framed_poses(), options.clip);
  std::vector<figure::StripRow> rows = {figure::strip_row(clip, motion_label(options.clip))};
  std::vector<figure::LabelledMotion> motions = {{motion_label(options.clip), &generated}};

  nlohmann::json report;
  MotionSamples reference;
  if (options.reference.empty()) {
    report = {{"generated", to_json(motion_statistics(generated))}};
  } else {
    const Clip reference_clip = read_motion_file(options.reference, bone_map);
    reference.add(reference_clip.framed_poses(), options.reference);
    report = to_json(compare_motion(generated, reference));
    const std::string label = motion_label(options.reference);
    rows.push_back(figure::strip_row(reference_clip, label));
    motions.push_back({label, &reference});
  }
  report["sources"] = {{"generated", options.clip},
                       {"reference", options.reference.empty() ? nlohmann::json(nullptr) : nlohmann::json(options.reference)}};

  if (!options.out.empty()) write_text_atomically(options.out, report.dump(2) + "\n");
  if (!options.strip.empty()) write_strip(options.strip, rows);
  if (!options.plot.empty()) image::write_png(options.plot, figure::draw_motion_distributions(motions));
  if (options.json)
    fmt::print("{}\n", report.dump());
  else
    print_table(report);
}

}  // namespace

void add_motion_command(CLI::App& app) {
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "motion",
      "How human a clip's motion is: arm speed (and its left/right balance), upper-arm raise, share of "
      "frames raised above 60 deg and near rest, jitter (e_absdiv at 90 deg); beside a reference clip or "
      "BVH of any length, both sides, their ratios and the Frechet distance of the per-frame poses "
      "(docs/evaluation.md)");
  sub->add_option("clip", options->clip, "Clip to measure (.clip.json)")->required();
  sub->add_option("--reference", options->reference,
                  "Reference motion: a clip (.clip.json) or BVH motion capture (.bvh, resampled to 15 fps)");
  sub->add_option("--bonemap", options->bone_map, "Bone map JSON for a BVH reference, instead of name detection");
  sub->add_flag("--json", options->json, "Print one JSON object instead of a table");
  sub->add_option("--out", options->out, "Also write the JSON report to this file");
  sub->add_option("--strip", options->strip,
                  "Write stick-figure strips (PNG): one row per motion over the shorter one's length, its poses "
                  "overlaid at the end");
  sub->add_option("--plot", options->plot,
                  "Write the distributions side by side (PNG): histograms of arm speed and upper-arm raise");
  sub->callback([options] { run(*options); });
}

}  // namespace gesturegen::cli
