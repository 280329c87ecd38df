#pragma once
// Picks the bone map for a rig from what the user gave (CLI --bonemap, the add-on's field):
// nothing or "auto" → detect_bone_map on the rig's joint names; a preset name ("mixamo", …,
// bone_map_preset_names()); otherwise the path of a bone-map JSON file. The result is checked
// against the rig: every name it uses must be one of the rig's joints.
#include <string>

#include "core/skeleton/bone_map.h"
#include "core/skeleton/rig.h"

namespace gesturegen {

// `rig_source` names the rig in messages (its path). Throws InputError naming the map's source
// and the joint field for a name the rig does not have.
BoneMap choose_bone_map(const Rig& rig, const std::string& rig_source, const std::string& argument);

// Throws InputError(map_source, "joints.<joint>", …) when a mapped name is not in the rig.
void check_bone_map_against_rig(const BoneMap& map, const std::string& map_source, const Rig& rig,
                                const std::string& rig_source);

}  // namespace gesturegen
