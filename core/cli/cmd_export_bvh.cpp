// gesturegen export-bvh: a clip as BVH motion on the default skeleton or a given rig's.
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/retarget_request_options.h"
#include "retarget/bvh_export.h"

namespace gesturegen::cli {

void add_export_bvh_command(CLI::App& app) {
  auto request = std::make_shared<RetargetRequest>();
  CLI::App* sub = app.add_subcommand(
      "export-bvh",
      "Export a gesture clip as BVH (for MotionBuilder, Maya, Blender): the clip retargeted onto the "
      "default character's skeleton (+y up, facing +z, metres) or onto a given rig's, rest pose with "
      "world-aligned joint axes, ZXY Euler channels in degrees (docs/retargeting.md)");
  const auto finish = add_retarget_request_options(sub, request, "default, or a rig file (.glb, .gltf, .vrm, .bvh)",
                                                   "Output .bvh", "default");
  sub->callback([request, finish] {
    finish();
    const BvhExportResult result = export_clip_bvh(*request);
    fmt::print("{}: {} joints, {} frames\n", request->out_path.string(), result.joints, result.frames);
  });
}

}  // namespace gesturegen::cli
