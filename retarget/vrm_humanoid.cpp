#include "retarget/vrm_humanoid.h"

#include <map>

#include "core/common/input_error.h"

namespace gesturegen {

using nlohmann::json;

std::optional<BoneMap> vrm_bone_map(const GltfDocument& document, const Rig& rig) {
  const json& extensions = document.json.value("extensions", json::object());
  if (!extensions.is_object()) return std::nullopt;
  std::map<std::string, json> bones;  // VRM bone name → its node index (as JSON, checked below)
  std::string field;
  if (extensions.contains("VRMC_vrm")) {
    field = "extensions.VRMC_vrm.humanoid.humanBones";
    const json& table = extensions["VRMC_vrm"].value("humanoid", json::object()).value("humanBones", json());
    if (!table.is_object()) throw InputError(document.source, field, "is missing or not an object");
    for (auto it = table.begin(); it != table.end(); ++it)
      bones[it.key()] = it.value().is_object() ? it.value().value("node", json()) : json();
  } else if (extensions.contains("VRM")) {
    field = "extensions.VRM.humanoid.humanBones";
    const json& table = extensions["VRM"].value("humanoid", json::object()).value("humanBones", json());
    if (!table.is_array()) throw InputError(document.source, field, "is missing or not an array");
    for (const json& entry : table)
      if (entry.is_object() && entry.contains("bone") && entry["bone"].is_string())
        bones[entry["bone"].get<std::string>()] = entry.value("node", json());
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
