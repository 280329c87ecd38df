// gesturegen retarget: a clip onto a skinned glTF rig, written as the rig plus one animation.
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "retarget/gltf_export.h"

namespace gesturegen::cli {

void add_retarget_command(CLI::App& app) {
  auto request = std::make_shared<RetargetRequest>();
  auto fps = std::make_shared<double>(0);
  CLI::App* sub = app.add_subcommand(
      "retarget",
      "Retarget a gesture clip onto a skinned glTF rig. The output is the rig file with every "
      "mesh, skin, material and animation kept, plus one animation appended last (LINEAR "
      "rotation keys at k/fps seconds) for the joints the clip moves (docs/retargeting.md)");
  sub->add_option("--clip", request->clip_path, "Gesture clip (.clip.json)")->required();
  sub->add_option("--rig", request->rig_path, "Skinned rig (.glb or .gltf)")->required();
  sub->add_option("--out", request->out_path, "Output file (.glb or .gltf)")->required();
  sub->add_option("--bonemap", request->bone_map,
                  "Bone map: auto (find joints by name), a preset (mixamo, mixamo-unprefixed, "
                  "rigify, unreal, default) or a bone-map JSON file (DESIGN §8)")
      ->default_val("auto");
  sub->add_option("--fps", *fps, "Keyframe rate of the output; the clip's rate when not given "
                                 "(rotations are resampled with slerp)");
  sub->add_option("--name", request->name, "Animation name (default: the clip file's name)");
  sub->callback([request, fps, sub] {
    if (sub->count("--fps")) request->fps = *fps;
    const RetargetResult result = retarget_clip_to_gltf(*request);
    fmt::print("{}: animation \"{}\", {} joints, {} keyframes at {} fps\n", request->out_path.string(),
               result.animation_name, result.animated_joints, result.keyframes, result.fps);
  });
}

}  // namespace gesturegen::cli
