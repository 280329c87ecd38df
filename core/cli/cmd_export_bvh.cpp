// gesturegen export-bvh: a clip as BVH motion on the default skeleton or a given rig's.
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "retarget/bvh_export.h"

namespace gesturegen::cli {

void add_export_bvh_command(CLI::App& app) {
  struct Options {
    std::string clip, out, rig = "default", bone_map = "auto";
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "export-bvh",
      "Export a gesture clip as BVH (for MotionBuilder, Maya, Blender): the clip retargeted onto the "
      "default character's skeleton (+y up, facing +z, metres) or onto a given rig's, rest pose with "
      "world-aligned joint axes, ZXY Euler channels in degrees (docs/retargeting.md)");
  sub->add_option("--clip", options->clip, "Gesture clip (.clip.json)")->required();
  sub->add_option("--out", options->out, "Output .bvh")->required();
  sub->add_option("--rig", options->rig, "default, or a rig file (.glb, .gltf, .bvh)")->default_val("default");
  sub->add_option("--bonemap", options->bone_map, "auto, a preset name or a bone-map JSON")->default_val("auto");
  sub->callback([options] {
    const BvhExportResult result = export_clip_bvh(options->clip, options->out, options->rig, options->bone_map);
    fmt::print("{}: {} joints, {} frames\n", options->out, result.joints, result.frames);
  });
}

}  // namespace gesturegen::cli
