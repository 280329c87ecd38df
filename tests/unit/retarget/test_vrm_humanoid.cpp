// VRM avatars are mapped from their own humanoid table (VRM 1.0 VRMC_vrm, VRM 0.x VRM), not by
// names: samples built here from the default character with every node renamed to something no
// name detection understands, plus the extension.
#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "retarget/clip_retargeting.h"
#include "retarget/default_rig.h"
#include "retarget/gltf_rig.h"
#include "retarget/vrm_humanoid.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

using nlohmann::json;

// The default character with nodes "bone_00" … and a humanoid table by node index; `version`
// 1 → VRMC_vrm (object), 0 → VRM (array).
GltfDocument vrm_sample(int version, bool with_neck = true) {
  GltfDocument document = default_rig_document();
  json& nodes = document.json["nodes"];
  std::map<std::string, int> node_of;
  for (size_t n = 0; n < nodes.size(); ++n) {
    if (nodes[n].contains("name")) node_of[nodes[n]["name"].get<std::string>()] = static_cast<int>(n);
    nodes[n]["name"] = "bone_" + std::to_string(n);
  }
  const std::pair<const char*, const char*> bones[] = {
      {"hips", "hips"}, {"spine", "spine_01"}, {"chest", "spine_02"}, {"upperChest", "spine_03"},
      {"neck", "neck"}, {"head", "head"}, {"leftShoulder", "clavicle.L"}, {"leftUpperArm", "upper_arm.L"},
      {"leftLowerArm", "forearm.L"}, {"leftHand", "hand.L"}, {"rightShoulder", "clavicle.R"},
      {"rightUpperArm", "upper_arm.R"}, {"rightLowerArm", "forearm.R"}, {"rightHand", "hand.R"}};
  json table = version == 1 ? json::object() : json::array();
  for (auto [vrm, ours] : bones) {
    if (!with_neck && std::string(vrm) == "neck") continue;
    if (version == 1) table[vrm] = {{"node", node_of.at(ours)}};
    else table.push_back({{"bone", vrm}, {"node", node_of.at(ours)}, {"useDefaultValues", true}});
  }
  const char* name = version == 1 ? "VRMC_vrm" : "VRM";
  document.json["extensionsUsed"] = json::array({name});
  document.json["extensions"][name] = {{"specVersion", version == 1 ? "1.0" : "0.0"}, {"humanoid", {{"humanBones", table}}}};
  return document;
}

TEST(VrmHumanoid, BothVersionsMapFromTheTableNotFromNames) {
  for (int version : {1, 0}) {
    const GltfDocument document = vrm_sample(version);
    const Rig rig = rig_from_gltf(document);
    EXPECT_THROW(detect_bone_map(rig.addresses(), "sample"), InputError);  // the names say nothing
    const auto map = vrm_bone_map(document, rig);
    ASSERT_TRUE(map);
    // Node names of the default character's bones, renamed: upper_arm.L is node 8 there.
    const Rig plain = default_rig_skeleton();
    for (int j = 0; j < ted10::kJointCount; ++j) {
      const BoneMap preset = bone_map_preset("default");
      if (!preset[j]) {
        EXPECT_FALSE((*map)[j]);
        continue;
      }
      ASSERT_TRUE((*map)[j]) << ted10::joint_names()[j];
      EXPECT_EQ(*(*map)[j], "bone_" + std::to_string(plain.find(*preset[j]))) << ted10::joint_names()[j];
    }
  }
}

TEST(VrmHumanoid, AVrmFileRetargetsWithAutoAndRefusesABrokenTable) {
  const auto dir = test::scratch_dir("vrm");
  write_gltf_document(vrm_sample(1), dir / "avatar.vrm");
  const RigAsset asset = load_rig_asset((dir / "avatar.vrm").string());
  ASSERT_TRUE(asset.declared_bone_map);
  EXPECT_EQ(*choose_rig_bone_map(asset, "auto")[ted10::kLeftShoulder], *(*asset.declared_bone_map)[ted10::kLeftShoulder]);
  EXPECT_FALSE(asset.mesh.empty());

  GltfDocument no_neck = vrm_sample(1, false);
  const auto map = vrm_bone_map(no_neck, rig_from_gltf(no_neck));
  ASSERT_TRUE(map);
  EXPECT_FALSE((*map)[ted10::kHead]);  // the head bone stands in for the missing neck
  EXPECT_TRUE((*map)[ted10::kNeck]);

  GltfDocument broken = vrm_sample(1);
  broken.json["extensions"]["VRMC_vrm"]["humanoid"]["humanBones"].erase("leftHand");
  try {
    vrm_bone_map(broken, rig_from_gltf(broken));
    FAIL() << "a table without leftHand was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("humanBones.leftHand"), std::string::npos) << error.what();
  }
  broken = vrm_sample(0);
  broken.json["extensions"]["VRM"]["humanoid"]["humanBones"][7]["node"] = 9999;
  EXPECT_THROW(vrm_bone_map(broken, rig_from_gltf(broken)), InputError);
}

}  // namespace
}  // namespace gesturegen
