#include "retarget/bone_map_choice.h"

#include <algorithm>

#include "core/common/input_error.h"

namespace gesturegen {

void check_bone_map_against_rig(const BoneMap& map, const std::string& map_source, const Rig& rig,
                                const std::string& rig_source) {
  for (int j = 0; j < ted10::kJointCount; ++j) {
    if (!map.joints[j]) continue;
    if (rig.find(*map.joints[j]) < 0)
      throw InputError(map_source, "joints." + std::string(ted10::joint_names()[j]),
                       "names \"" + *map.joints[j] + "\", which is not a joint of " + rig_source +
                           " (unnamed joints are written \"#<node index>\")");
  }
}

BoneMap choose_bone_map(const Rig& rig, const std::string& rig_source, const std::string& argument) {
  if (argument.empty() || argument == "auto") return detect_bone_map(rig.addresses(), rig_source);
  const auto presets = bone_map_preset_names();
  if (std::find(presets.begin(), presets.end(), argument) != presets.end()) {
    BoneMap map = bone_map_preset(argument);
    check_bone_map_against_rig(map, "bone map preset " + argument, rig, rig_source);
    return map;
  }
  BoneMap map = read_bone_map(argument);
  check_bone_map_against_rig(map, argument, rig, rig_source);
  return map;
}

}  // namespace gesturegen
