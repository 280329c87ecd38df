// gesturegen import-bvh: BVH motion capture → a ted10 clip (dataset frame, 15 fps).
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/common/input_error.h"
#include "core/data/bvh_import.h"

namespace gesturegen::cli {

void add_import_bvh_command(CLI::App& app) {
  struct Options {
    std::string input, output, bone_map;
    double fps = 15.0;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "import-bvh",
      "Convert BVH motion capture to a ted10 clip: joints found by name (Mixamo, Bandai, CMU, "
      "SMPL-X, Rigify, ...) or by --bonemap, turned into the dataset frame by the body's own up "
      "and facing (Y-up or Z-up, any unit), resampled by interpolating joint rotations");
  sub->add_option("input", options->input, "BVH file")->required();
  sub->add_option("--out", options->output, "Output clip (.clip.json)")->required();
  sub->add_option("--bonemap", options->bone_map, "Bone map JSON (gesturegen-bonemap) instead of name detection");
  sub->add_option("--fps", options->fps, "Output frame rate (default 15)");
  sub->callback([options] {
    BvhImportOptions import_options;
    import_options.fps = options->fps;
    if (!(options->fps > 0)) throw InputError("--fps", "", "must be positive");
    if (!options->bone_map.empty()) import_options.bone_map = read_bone_map(options->bone_map);
    const BvhImport result = import_bvh_file(options->input, import_options);
    write_clip(options->output, result.clip);
    const auto& up = result.body_frame.up_in_file;
    const auto& facing = result.body_frame.facing_in_file;
    fmt::print(stderr, "{}: {} frames at {} fps; file up ({:.2f}, {:.2f}, {:.2f}), facing ({:.2f}, {:.2f}, {:.2f})\n",
               options->output, result.clip.frame_count(), result.clip.fps, up.x(), up.y(), up.z(),
               facing.x(), facing.y(), facing.z());
  });
}

}  // namespace gesturegen::cli
