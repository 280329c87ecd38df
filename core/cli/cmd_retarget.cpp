// gesturegen retarget: a clip onto a skinned glTF rig, written as the rig plus one animation.
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/retarget_request_options.h"
#include "retarget/gltf_export.h"

namespace gesturegen::cli {

void add_retarget_command(CLI::App& app) {
  auto request = std::make_shared<RetargetRequest>();
  CLI::App* sub = app.add_subcommand(
      "retarget",
      "Retarget a gesture clip onto a skinned glTF rig. The output is the rig file with every "
      "mesh, skin, material and animation kept, plus one animation appended last (LINEAR "
      "rotation keys at k/fps seconds) for the joints the clip moves; forearms and hands are kept "
      "out of the torso (docs/retargeting.md)");
  const auto finish = add_retarget_request_options(sub, request, "Skinned rig (.glb, .gltf, .vrm) or default",
                                                   "Output file (.glb, .gltf or .vrm)");
  sub->add_option("--name", request->name, "Animation name (default: the clip file's name)");
  sub->callback([request, finish] {
    finish();
    const RetargetResult result = retarget_clip_to_gltf(*request);
    fmt::print("{}: animation \"{}\", {} joints, {} keyframes at {} fps", request->out_path.string(),
               result.animation_name, result.animated_joints, result.keyframes, result.fps);
    if (request->options.keep_hands_out)
      fmt::print("; hands kept out of the torso on {} of {} frames", result.hands.frames_adjusted, result.hands.frames);
    fmt::print("\n");
  });
}

}  // namespace gesturegen::cli
