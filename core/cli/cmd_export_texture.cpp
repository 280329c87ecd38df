// gesturegen export-texture: a clip baked into an OpenEXR rotation texture (rows = frames,
// columns = bones, RGBA = local quaternion xyzw).
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "retarget/texture_export.h"

namespace gesturegen::cli {

void add_export_texture_command(CLI::App& app) {
  auto request = std::make_shared<TextureExportRequest>();
  CLI::App* sub = app.add_subcommand(
      "export-texture",
      "Bake a gesture clip into an OpenEXR animation texture for GPU skinning: rows = frames, "
      "columns = the rig's animated bones, RGBA = each bone's local rotation quaternion (x, y, z, w), "
      "lossless ZIP; header attributes gesturegen/fps, gesturegen/frames, gesturegen/bones");
  sub->add_option("--clip", request->clip_path, "Gesture clip (.clip.json)")->required();
  sub->add_option("--rig", request->rig_path, "Rig (.glb, .gltf, .bvh) or default")->required();
  sub->add_option("--out", request->out_path, "Output .exr")->required();
  sub->add_option("--bonemap", request->bone_map, "auto, a preset name or a bone-map JSON")->default_val("auto");
  sub->add_flag("--half", request->half, "16-bit half floats instead of 32-bit floats");
  sub->callback([request] {
    const JointAnimation animation = export_clip_texture(*request);
    fmt::print("{}: {} bones × {} frames at {} fps ({})\n", request->out_path.string(), animation.joints.size(),
               animation.frame_count(), animation.fps, request->half ? "half" : "float");
  });
}

}  // namespace gesturegen::cli
