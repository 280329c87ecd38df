// gesturegen rig: make the bundled default character; inspect a rig and its bone map.
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "retarget/bone_map_choice.h"
#include "retarget/default_rig.h"
#include "retarget/rig_file.h"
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
      "inspect", "List a rig's joints (glTF/BVH) and the ted10 bone map retargeting would use");
  inspect_cmd->add_option("rig", inspect->rig, "Rig file (.glb, .gltf or .bvh)")->required();
  inspect_cmd->add_option("--bonemap", inspect->bone_map, "auto, a preset name or a bone-map JSON")
      ->default_val("auto");
  inspect_cmd->add_option("--bonemap-out", inspect->bone_map_out,
                          "Also write that bone map as JSON (a file to edit, or for scripts such as the study renderer)");
  inspect_cmd->callback([inspect] {
    const Rig rig = read_rig_file(inspect->rig);
    const auto positions = world_positions(rig);
    fmt::print("{} joints\n", rig.joints.size());
    for (size_t j = 0; j < rig.joints.size(); ++j) {
      int depth = 0;
      for (int p = rig.joints[j].parent; p >= 0; p = rig.joints[p].parent) ++depth;
      fmt::print("{:>4}  {}{}  ({:.4g}, {:.4g}, {:.4g})\n", j, std::string(2 * depth, ' '),
                 rig.address(static_cast<int>(j)), positions[j].x(), positions[j].y(), positions[j].z());
    }
    const BoneMap map = choose_bone_map(rig, inspect->rig.string(), inspect->bone_map);
    const RetargetSolver solver(rig, map, inspect->rig.string());  // checks it can hold a humanoid
    fmt::print("{}\n", bone_map_to_json(map).dump(2));
    if (!inspect->bone_map_out.empty())
      write_text_atomically(inspect->bone_map_out, bone_map_to_json(map).dump(2) + "\n");
  });
}

}  // namespace gesturegen::cli
