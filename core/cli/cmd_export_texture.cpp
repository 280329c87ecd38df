// gesturegen export-texture: a clip baked into an OpenEXR rotation texture (rows = frames,
// columns = bones, RGBA = local quaternion xyzw).
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/retarget_request_options.h"
#include "retarget/texture_export.h"

namespace gesturegen::cli {

void add_export_texture_command(CLI::App& app) {
  auto request = std::make_shared<RetargetRequest>();
  auto half = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "export-texture",
      "Bake a gesture clip into an OpenEXR animation texture for GPU skinning: rows = frames, "
      "columns = the rig's animated bones, RGBA = each bone's local rotation quaternion (x, y, z, w), "
      "lossless ZIP; header attributes gesturegen/fps, gesturegen/frames, gesturegen/bones");
  const auto finish = add_retarget_request_options(sub, request, "Rig (.glb, .gltf, .vrm, .bvh) or default",
                                                   "Output .exr");
  sub->add_flag("--half", *half, "16-bit half floats instead of 32-bit floats");
  sub->callback([request, half, finish] {
    finish();
    const JointAnimation animation = export_clip_texture(*request, *half);
    fmt::print("{}: {} bones × {} frames at {} fps ({})\n", request->out_path.string(), animation.joints.size(),
               animation.frame_count(), animation.fps, *half ? "half" : "float");
  });
}

}  // namespace gesturegen::cli
