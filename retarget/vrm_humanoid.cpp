#include "retarget/vrm_humanoid.h"

#include <map>

#include "core/common/input_error.h"
#include "core/common/json_fields.h"

namespace gesturegen {

using nlohmann::json;

std::optional<BoneMap> vrm_bone_map(const GltfDocument& document, const Rig& rig) {
  const JsonFields extensions = JsonFields(document.json, document.source, "").fields("extensions");
  std::map<std::string, json> bones;  // VRM bone name → its node index (as JSON, checked below)
  std::string field;
  if (extensions.has("VRMC_vrm")) {
    field = "extensions.VRMC_vrm.humanoid.humanBones";
    const JsonFields humanoid = extensions.fields("VRMC_vrm").fields("humanoid");
    if (!humanoid.has("humanBones")) throw InputError(document.source, field, "is missing");
    for (const auto& [bone, entry] : humanoid.object("humanBones").items())
      bones[bone] = entry.is_object() && entry.contains("node") ? entry["node"] : json();
  } else if (extensions.has("VRM")) {
    field = "extensions.VRM.humanoid.humanBones";
    const JsonFields humanoid = extensions.fields("VRM").fields("humanoid");
    if (!humanoid.has("humanBones")) throw InputError(document.source, field, "is missing");
    for (const json& entry : humanoid.array("humanBones"))
      if (entry.is_object() && entry.contains("bone") && entry["bone"].is_string())
        bones[entry["bone"].get<std::string>()] = entry.contains("node") ? entry["node"] : json();
  } else {
    return std::nullopt;
  }
  auto address = [&](const std::string& bone) -> std::optional<std::string> {
    const auto it = bones.find(bone);
    if (it == bones.end()) return std::nullopt;
    if (!it->second.is_number_integer())
      throw InputError(document.source, field + "." + bone, "has no integer \"node\"");
    const int joint = rig.find("#" + std::to_string(it->second.get<int>()));
    if (joint < 0)
      throw InputError(document.source, field + "." + bone,
                       "names node " + it->second.dump() + ", which is not a joint of the skin");
    return rig.address(joint);
  };
  const std::pair<int, const char*> table[] = {
      {ted10::kSpine, "spine"},           {ted10::kNeck, "neck"},           {ted10::kHead, "head"},
      {ted10::kLeftShoulder, "leftUpperArm"},  {ted10::kLeftElbow, "leftLowerArm"},  {ted10::kLeftWrist, "leftHand"},
      {ted10::kRightShoulder, "rightUpperArm"}, {ted10::kRightElbow, "rightLowerArm"}, {ted10::kRightWrist, "rightHand"}};
  BoneMap map;
  for (auto [joint, bone] : table) map.joints[joint] = address(bone);
  if (!map.joints[ted10::kNeck]) map.joints[ted10::kNeck].swap(map.joints[ted10::kHead]);
  for (auto [joint, bone] : table)
    if (bone_map_joint_required(joint) && !map.joints[joint])
      throw InputError(document.source, field + "." + bone,
                       joint == ted10::kNeck ? "is missing, and so is head" : "is missing (VRM requires it)");
  return map;
}

}  // namespace gesturegen
