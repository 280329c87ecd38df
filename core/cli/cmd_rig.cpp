// gesturegen rig: make the bundled default character; inspect a rig and its bone map.
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/data/clip.h"
#include "retarget/clip_retargeting.h"
#include "retarget/hand_clearance_check.h"
#include "retarget/default_rig.h"
#include "retarget/retarget_solver.h"

namespace gesturegen::cli {

namespace {

std::filesystem::path default_bone_map_path(const std::filesystem::path& out) {
  std::filesystem::path path = out;
  return path.replace_extension(".bonemap.json");
}

}  // namespace

void add_rig_command(CLI::App& app) {
  CLI::App* rig = app.add_subcommand("rig", "Make the default rig, inspect a rig");
  rig->require_subcommand(1);

  struct MakeOptions {
    std::filesystem::path out = "assets/rigs/default.glb", bone_map;
  };
  auto make = std::make_shared<MakeOptions>();
  CLI::App* make_default = rig->add_subcommand(
      "make-default",
      "Build the bundled default character (full-body humanoid armature with a skinned mesh, "
      "glTF frame, metres) and its bone map");
  make_default->add_option("--out", make->out, "Output .glb or .gltf")->default_val("assets/rigs/default.glb");
  make_default->add_option("--bonemap-out", make->bone_map,
                           "Bone-map JSON to write (default: OUT with .bonemap.json)");
  make_default->callback([make] {
    const auto bone_map = make->bone_map.empty() ? default_bone_map_path(make->out) : make->bone_map;
    const DefaultRigStats stats = write_default_rig(make->out, bone_map);
    fmt::print("{}: {} joints, {} vertices, {} triangles; bone map {}\n", make->out.string(), stats.joints,
               stats.vertices, stats.triangles, bone_map.string());
  });

  struct InspectOptions {
    std::filesystem::path rig;
    std::string bone_map = "auto";
    std::filesystem::path bone_map_out;
  };
  auto inspect = std::make_shared<InspectOptions>();
  CLI::App* inspect_cmd = rig->add_subcommand(
      "inspect", "List a rig's joints (glTF/VRM/BVH) and the ted10 bone map retargeting would use");
  inspect_cmd->add_option("rig", inspect->rig, "Rig file (.glb, .gltf, .vrm or .bvh)")->required();
  inspect_cmd->add_option("--bonemap", inspect->bone_map, "auto, a preset name or a bone-map JSON")
      ->default_val("auto");
  inspect_cmd->add_option("--bonemap-out", inspect->bone_map_out,
                          "Also write that bone map as JSON (a file to edit, or for scripts such as the study renderer)");
  inspect_cmd->callback([inspect] {
    const RigAsset asset = load_rig_asset(inspect->rig.string());
    const Rig& rig = asset.rig;
    const auto positions = world_positions(rig);
    fmt::print("{} joints\n", rig.joints.size());
    for (size_t j = 0; j < rig.joints.size(); ++j) {
      int depth = 0;
      for (int p = rig.joints[j].parent; p >= 0; p = rig.joints[p].parent) ++depth;
      fmt::print("{:>4}  {}{}  ({:.4g}, {:.4g}, {:.4g})\n", j, std::string(2 * depth, ' '),
                 rig.address(static_cast<int>(j)), positions[j].x(), positions[j].y(), positions[j].z());
    }
    const BoneMap map = choose_rig_bone_map(asset, inspect->bone_map);
    const RetargetSolver solver(rig, map, inspect->rig.string());  // checks it can hold a humanoid
    fmt::print("{}\n", bone_map_to_json(map).dump(2));
    if (!inspect->bone_map_out.empty())
      write_text_atomically(inspect->bone_map_out, bone_map_to_json(map).dump(2) + "\n");
  });

  struct HandsOptions {
    std::filesystem::path clip;
    std::string rig = "default";
    RetargetOptions options;
  };
  auto hands = std::make_shared<HandsOptions>();
  auto fps = std::make_shared<double>(0);
  CLI::App* hands_cmd = rig->add_subcommand(
      "hands",
      "Check the hands-out-of-the-body rule on a clip: the share of frames with a hand inside the "
      "torso mesh with and without it, the wrists' jitter, and how far the arms moved (docs/retargeting.md)");
  hands_cmd->add_option("--clip", hands->clip, "Gesture clip (.clip.json)")->required();
  hands_cmd->add_option("--rig", hands->rig, "default, or a rig file (.glb, .gltf, .vrm, .bvh)")->default_val("default");
  hands_cmd->add_option("--bonemap", hands->options.bone_map, "auto, a preset name or a bone-map JSON")->default_val("auto");
  hands_cmd->add_option("--fps", *fps, "Keyframe rate to check at (the clip's when not given)");
  hands_cmd->add_flag("--json", "Print the numbers as one JSON object");
  hands_cmd->callback([hands, fps, hands_cmd] {
    if (hands_cmd->count("--fps")) hands->options.fps = *fps;
    const Clip clip = read_clip(hands->clip);
    const RigAsset asset = load_rig_asset(hands->rig);
    const HandClearanceCheck check = check_hand_clearance(clip.framed_poses(), asset, hands->options);
    if (hands_cmd->count("--json")) {
      const nlohmann::json report{
          {"rig", asset.source}, {"frames", check.frames}, {"frames_adjusted", check.frames_adjusted},
          {"torso_from_mesh", check.torso_from_mesh}, {"measured_on_mesh", check.before.frames > 0},
          {"hand_inside_before", check.before.frames_with_hand_inside}, {"hand_inside_after", check.after.frames_with_hand_inside},
          {"forearm_inside_before", check.before.frames_with_forearm_inside},
          {"forearm_inside_after", check.after.frames_with_forearm_inside},
          {"largest_change_adjusted_deg", check.largest_change_adjusted_deg},
          {"largest_change_elsewhere_deg", check.largest_change_elsewhere_deg},
          {"jitter_before", check.jitter_before / check.shoulder_width},
          {"jitter_after", check.jitter_after / check.shoulder_width}};
      fmt::print("{}\n", report.dump(2));
      return;
    }
    fmt::print("{}: {} frames; torso volume from the {}\n", asset.source, check.frames,
               check.torso_from_mesh ? "skinned mesh" : "bone lengths (no mesh)");
    if (check.before.frames) {
      fmt::print("hand inside the torso mesh: {} frames ({:.2f} %) without the rule, {} ({:.2f} %) with it\n",
                 check.before.frames_with_hand_inside, 100 * check.before.share(), check.after.frames_with_hand_inside,
                 100 * check.after.share());
      fmt::print("forearm inside the torso mesh: {} frames ({:.2f} %) without the rule, {} ({:.2f} %) with it\n",
                 check.before.frames_with_forearm_inside, 100 * check.before.forearm_share(),
                 check.after.frames_with_forearm_inside, 100 * check.after.forearm_share());
    }
    else
      fmt::print("hand inside the torso mesh: not measured (the rig has no skinned mesh)\n");
    fmt::print("frames the rule changed: {} ({:.2f} %); largest arm-direction change there {:.2f} deg, elsewhere {:.4f} deg\n",
               check.frames_adjusted, check.frames ? 100.0 * static_cast<double>(check.frames_adjusted) / static_cast<double>(check.frames) : 0.0,
               check.largest_change_adjusted_deg, check.largest_change_elsewhere_deg);
    fmt::print("wrist jitter (RMS second difference, shoulder widths per frame²): {:.6f} without, {:.6f} with\n",
               check.jitter_before / check.shoulder_width, check.jitter_after / check.shoulder_width);
  });
}

}  // namespace gesturegen::cli
