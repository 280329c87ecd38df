#pragma once
// Bone maps (shared by BVH import in core/data and retargeting in retarget/): which rig joint sits at each ted10 joint (DESIGN §8).
//   {"format": "gesturegen-bonemap", "version": 1, "joints": {"spine": NAME, "neck": NAME,
//    "nose": NAME|null, "head": NAME|null, "l_shoulder": …, "l_elbow": …, "l_wrist": …,
//    "r_shoulder": …, "r_elbow": …, "r_wrist": …}}
// NAME is a rig joint name or "#<index>" for rigs whose joints have no names. "l_" is the
// character's own left (ted10 joints 4–6).
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/skeleton/ted10.h"

namespace gesturegen {

struct BoneMap {
  // ted10 joint index → rig joint name; nose and head may be absent.
  std::array<std::optional<std::string>, ted10::kJointCount> joints;
};

BoneMap read_bone_map(const std::filesystem::path& path);  // throws InputError
void write_bone_map(const std::filesystem::path& path, const BoneMap& map);

// Built-in presets by name: "mixamo", "rigify", "unreal", "default".
std::vector<std::string> bone_map_preset_names();
BoneMap bone_map_preset(const std::string& name);

// Finds the ted10 joints among `joint_names` by name variants (Mixamo with or without the
// "mixamorig:" prefix, Rigify DEF-, Unreal mannequin, BEAT/SMPL-X, Bandai "UpperArm_L", CMU,
// case, separator and side-marker variants). Throws InputError listing every required joint
// it could not find.
BoneMap detect_bone_map(const std::vector<std::string>& joint_names, const std::string& source);

}  // namespace gesturegen
