#include "core/cli/retarget_request_options.h"

namespace gesturegen::cli {

std::function<void()> add_retarget_request_options(CLI::App* sub, const std::shared_ptr<RetargetRequest>& request,
                                                   const std::string& rig_help, const std::string& out_help,
                                                   const std::string& rig_default) {
  sub->add_option("--clip", request->clip_path, "Gesture clip (.clip.json)")->required();
  CLI::Option* rig = sub->add_option("--rig", request->rig_path, rig_help);
  if (rig_default.empty()) rig->required(); else rig->default_val(rig_default);
  sub->add_option("--out", request->out_path, out_help)->required();
  sub->add_option("--bonemap", request->options.bone_map,
                  "Bone map: auto (a VRM's own humanoid table, else the joints found by name), a preset "
                  "(mixamo, mixamo-unprefixed, rigify, unreal, default) or a bone-map JSON file (DESIGN §8)")
      ->default_val("auto");
  auto fps = std::make_shared<double>(0);
  sub->add_option("--fps", *fps, "Keyframe rate of the output; the clip's when not given (rotations are "
                                 "resampled with slerp over the clip's span)");
  sub->add_flag("--no-body-collision", "Do not keep the forearms and hands out of the torso (they follow "
                                       "the clip's directions exactly, even through the body)");
  return [request, fps, sub] {
    if (sub->count("--fps")) request->options.fps = *fps;
    request->options.keep_hands_out = sub->count("--no-body-collision") == 0;
  };
}

}  // namespace gesturegen::cli
