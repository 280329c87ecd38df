// Bone maps: the JSON format of DESIGN §8, the presets, and detection by name variants. The
// expected maps below are written out by hand from each rig family's published bone names.
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/skeleton/bone_map.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

using nlohmann::json;

// The expected map as {spine, neck, head, l_shoulder, l_elbow, l_wrist, r_shoulder, r_elbow,
// r_wrist}; nose expected null.
void expect_map(const BoneMap& map, const std::array<std::string, 9>& expected) {
  const int order[9] = {ted10::kSpine, ted10::kNeck, ted10::kHead, ted10::kLeftShoulder,
                        ted10::kLeftElbow, ted10::kLeftWrist, ted10::kRightShoulder,
                        ted10::kRightElbow, ted10::kRightWrist};
  for (int i = 0; i < 9; ++i) {
    const auto& got = map.joints[order[i]];
    ASSERT_TRUE(got.has_value()) << ted10::joint_names()[order[i]];
    EXPECT_EQ(*got, expected[i]) << ted10::joint_names()[order[i]];
  }
  EXPECT_FALSE(map.joints[ted10::kNose].has_value());
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no InputError)";
}

const std::vector<std::string> kMixamoNames = {
    "mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Spine2",
    "mixamorig:Neck", "mixamorig:Head", "mixamorig:HeadTop_End", "mixamorig:LeftShoulder",
    "mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand",
    "mixamorig:LeftHandThumb1", "mixamorig:RightShoulder", "mixamorig:RightArm",
    "mixamorig:RightForeArm", "mixamorig:RightHand", "mixamorig:LeftUpLeg", "mixamorig:LeftLeg",
    "mixamorig:RightUpLeg", "mixamorig:RightLeg"};

TEST(BoneMapDetect, MixamoWithPrefixMatchesPreset) {
  const BoneMap map = detect_bone_map(kMixamoNames, "mixamo rig");
  expect_map(map, {"mixamorig:Spine", "mixamorig:Neck", "mixamorig:Head", "mixamorig:LeftArm",
                   "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:RightArm",
                   "mixamorig:RightForeArm", "mixamorig:RightHand"});
  EXPECT_EQ(map.joints, bone_map_preset("mixamo").joints);
}

TEST(BoneMapDetect, MixamoWithoutPrefixAndOtherNamespace) {
  std::vector<std::string> bare, other;
  for (const auto& name : kMixamoNames) {
    bare.push_back(name.substr(name.find(':') + 1));
    other.push_back("mixamorig7:" + bare.back());
  }
  EXPECT_EQ(detect_bone_map(bare, "bare").joints, bone_map_preset("mixamo-unprefixed").joints);
  EXPECT_EQ(*detect_bone_map(other, "other")[ted10::kLeftElbow], "mixamorig7:LeftForeArm");
}

TEST(BoneMapDetect, RigifyUsesDeformBonesAndSpine001) {
  const std::vector<std::string> names = {
      "root", "ORG-spine", "MCH-spine", "DEF-spine", "DEF-spine.001", "DEF-spine.002",
      "DEF-spine.003", "DEF-spine.004", "DEF-spine.005", "DEF-spine.006", "DEF-shoulder.L",
      "DEF-upper_arm.L", "DEF-upper_arm.L.001", "DEF-forearm.L", "DEF-forearm.L.001",
      "DEF-hand.L", "DEF-shoulder.R", "DEF-upper_arm.R", "DEF-upper_arm.R.001", "DEF-forearm.R",
      "DEF-forearm.R.001", "DEF-hand.R", "upper_arm_fk.L", "forearm_fk.L", "hand_ik.L",
      "ORG-upper_arm.L", "ORG-forearm.L", "ORG-hand.L", "DEF-thigh.L"};
  const BoneMap map = detect_bone_map(names, "rigify rig");
  expect_map(map, {"DEF-spine.001", "DEF-spine.004", "DEF-spine.006", "DEF-upper_arm.L",
                   "DEF-forearm.L", "DEF-hand.L", "DEF-upper_arm.R", "DEF-forearm.R",
                   "DEF-hand.R"});
  EXPECT_EQ(map.joints, bone_map_preset("rigify").joints);
}

TEST(BoneMapDetect, UnrealMannequinSkipsTwistBones) {
  const std::vector<std::string> names = {
      "root", "pelvis", "spine_01", "spine_02", "spine_03", "clavicle_l", "upperarm_l",
      "upperarm_twist_01_l", "lowerarm_l", "lowerarm_twist_01_l", "hand_l", "clavicle_r",
      "upperarm_r", "upperarm_twist_01_r", "lowerarm_r", "hand_r", "neck_01", "head",
      "thigh_l", "calf_l", "ik_hand_root"};
  expect_map(detect_bone_map(names, "ue4"),
             {"spine_01", "neck_01", "head", "upperarm_l", "lowerarm_l", "hand_l", "upperarm_r",
              "lowerarm_r", "hand_r"});
  EXPECT_EQ(detect_bone_map(names, "ue4").joints, bone_map_preset("unreal").joints);
}

TEST(BoneMapDetect, BandaiShoulderIsClavicleUpperArmIsShoulderJoint) {
  // Bandai-Namco motion dataset: Shoulder_L is the clavicle; the ted10 shoulder joint is the
  // head of UpperArm_L.
  const std::vector<std::string> names = {
      "joint_Root", "Hips", "Spine", "Chest", "Neck", "Head", "Shoulder_L", "UpperArm_L",
      "LowerArm_L", "Hand_L", "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R", "UpperLeg_L",
      "LowerLeg_L", "Foot_L", "Toes_L"};
  expect_map(detect_bone_map(names, "bandai"),
             {"Spine", "Neck", "Head", "UpperArm_L", "LowerArm_L", "Hand_L", "UpperArm_R",
              "LowerArm_R", "Hand_R"});
}

TEST(BoneMapDetect, CmuSpineIsLowerBack) {
  const std::vector<std::string> names = {
      "Hips", "LHipJoint", "LeftUpLeg", "LowerBack", "Spine", "Spine1", "Neck", "Neck1",
      "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "LeftFingerBase",
      "LThumb", "RightShoulder", "RightArm", "RightForeArm", "RightHand"};
  expect_map(detect_bone_map(names, "cmu"),
             {"LowerBack", "Neck", "Head", "LeftArm", "LeftForeArm", "LeftHand", "RightArm",
              "RightForeArm", "RightHand"});
}

TEST(BoneMapDetect, SmplxShoulderIsUpperArmBecauseCollarIsClavicle) {
  const std::vector<std::string> names = {
      "pelvis", "left_hip", "right_hip", "spine1", "left_knee", "spine2", "spine3", "neck",
      "left_collar", "right_collar", "head", "left_shoulder", "right_shoulder", "left_elbow",
      "right_elbow", "left_wrist", "right_wrist", "jaw", "left_eye_smplhf", "left_index1"};
  expect_map(detect_bone_map(names, "smplx"),
             {"spine1", "neck", "head", "left_shoulder", "left_elbow", "left_wrist",
              "right_shoulder", "right_elbow", "right_wrist"});
}

TEST(BoneMapDetect, SideMarkerAndSeparatorVariants) {
  // Each spelling of the left upper arm, with its right twin, next to a minimal body.
  const std::vector<std::pair<std::string, std::string>> spellings = {
      {"L_UpperArm", "R_UpperArm"}, {"upperarm_L", "upperarm_R"}, {"upper_arm.L", "upper_arm.R"},
      {"LeftUpperArm", "RightUpperArm"}, {"left_upper_arm", "right_upper_arm"},
      {"UPPERARM-L", "UPPERARM-R"}, {"Bip01 L UpperArm", "Bip01 R UpperArm"},
      {"leftarm", "rightarm"}, {"upperarm.l", "upperarm.r"}};
  for (const auto& [l, r] : spellings) {
    const std::vector<std::string> names = {"Spine", "Neck", l, "l_elbow", "l_wrist", r,
                                            "r_elbow", "r_wrist"};
    const BoneMap map = detect_bone_map(names, "variant");
    EXPECT_EQ(map[ted10::kLeftShoulder].value_or(""), l);
    EXPECT_EQ(map[ted10::kRightShoulder].value_or(""), r);
    EXPECT_EQ(map[ted10::kLeftElbow].value_or(""), "l_elbow");
    EXPECT_FALSE(map[ted10::kHead].has_value());
  }
}

TEST(BoneMapDetect, Ted10NamesAndNoseAreFound) {
  std::vector<std::string> names;
  for (auto name : ted10::joint_names()) names.emplace_back(name);
  const BoneMap map = detect_bone_map(names, "ted10");
  for (int j = 0; j < ted10::kJointCount; ++j)
    EXPECT_EQ(map[j].value_or(""), std::string(ted10::joint_names()[j]));
}

TEST(BoneMapDetect, DefaultPresetMatchesDetection) {
  const std::vector<std::string> names = {
      "hips", "spine_01", "spine_02", "spine_03", "neck", "head", "clavicle.L", "upper_arm.L",
      "forearm.L", "hand.L", "clavicle.R", "upper_arm.R", "forearm.R", "hand.R", "thigh.L"};
  EXPECT_EQ(detect_bone_map(names, "default").joints, bone_map_preset("default").joints);
}

TEST(BoneMapDetect, MissingArmsAreListed) {
  const std::string message = error_of([] {
    detect_bone_map({"Hips", "Spine", "Neck", "Head", "LeftArm", "LeftLeg"}, "legs.glb");
  });
  EXPECT_NE(message.find("legs.glb: joints:"), std::string::npos) << message;
  EXPECT_NE(message.find("l_elbow"), std::string::npos) << message;
  EXPECT_NE(message.find("r_shoulder"), std::string::npos) << message;
  EXPECT_NE(message.find("r_wrist"), std::string::npos) << message;
  EXPECT_EQ(message.find("l_shoulder,"), std::string::npos) << message;  // found, not listed
}

TEST(BoneMapPreset, UnknownPresetNamesTheKnownOnes) {
  const std::string message = error_of([] { bone_map_preset("maya"); });
  EXPECT_NE(message.find("maya"), std::string::npos);
  EXPECT_NE(message.find("rigify"), std::string::npos);
}

TEST(BoneMapJson, RoundTripKeepsEveryJointAndNull) {
  BoneMap map = bone_map_preset("unreal");
  map.joints[ted10::kNose] = "#12";
  const auto path = test::scratch_dir("bone_map_json") / "map.json";
  write_bone_map(path, map);
  EXPECT_EQ(read_bone_map(path).joints, map.joints);
  map.joints[ted10::kHead].reset();
  write_bone_map(path, map);
  const json document = json::parse(std::ifstream(path));
  EXPECT_TRUE(document["joints"]["head"].is_null());
  EXPECT_EQ(document["format"], "gesturegen-bonemap");
  EXPECT_EQ(read_bone_map(path).joints, map.joints);
}

TEST(BoneMapJson, BadDocumentsNameFileAndField) {
  const json good = bone_map_to_json(bone_map_preset("mixamo"));
  auto error_with = [&](const std::function<void(json&)>& edit) {
    json document = good;
    edit(document);
    return error_of([&] { parse_bone_map(document, "rig.bonemap.json"); });
  };
  EXPECT_EQ(error_with([](json&) {}), "(no InputError)");
  EXPECT_NE(error_with([](json& d) { d["format"] = "bonemap"; }).find("rig.bonemap.json: format"),
            std::string::npos);
  EXPECT_NE(error_with([](json& d) { d["version"] = 2; }).find("rig.bonemap.json: version"),
            std::string::npos);
  EXPECT_NE(error_with([](json& d) { d["joints"].erase("l_elbow"); })
                .find("rig.bonemap.json: joints.l_elbow: is missing"),
            std::string::npos);
  EXPECT_NE(error_with([](json& d) { d["joints"]["r_wrist"] = nullptr; })
                .find("joints.r_wrist"),
            std::string::npos);
  EXPECT_NE(error_with([](json& d) { d["joints"]["l_knee"] = "LeftLeg"; }).find("joints.l_knee"),
            std::string::npos);
  EXPECT_NE(error_with([](json& d) { d["joints"]["neck"] = 3; }).find("joints.neck"),
            std::string::npos);
  EXPECT_NE(error_with([](json& d) { d["joints"]["neck"] = d["joints"]["spine"]; })
                .find("already mapped to spine"),
            std::string::npos);
  // head may be null or absent
  EXPECT_EQ(error_with([](json& d) { d["joints"].erase("head"); }), "(no InputError)");
}

TEST(BoneMapJson, UnreadableFileNamesThePath) {
  const auto dir = test::scratch_dir("bone_map_bad_file");
  std::ofstream(dir / "broken.json") << "{\"format\": ";
  EXPECT_NE(error_of([&] { read_bone_map(dir / "broken.json"); }).find("broken.json"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_bone_map(dir / "absent.json"); }).find("absent.json"),
            std::string::npos);
}

TEST(BoneMapJson, AnUnknownKeyIsRefusedNamingTheFileAndTheKey) {
  BoneMap map = bone_map_preset("mixamo");
  map.controls["l_elbow"] = "forearm_fk.L";
  map.fk_switches.push_back({"upper_arm_parent.L", "IK_FK", 1.0});
  const json written = bone_map_to_json(map);  // with controls and switches: every key we write
  EXPECT_EQ(error_of([&] { parse_bone_map(written, "rig.bonemap.json"); }), "(no InputError)");
  json misspelled = written;
  misspelled["contorls"] = misspelled["controls"];
  EXPECT_EQ(error_of([&] { parse_bone_map(misspelled, "rig.bonemap.json"); }),
            "rig.bonemap.json: contorls: is not a known setting");
  json in_a_switch = written;
  in_a_switch["fk_switches"][0]["vlaue"] = 0;
  EXPECT_EQ(error_of([&] { parse_bone_map(in_a_switch, "rig.bonemap.json"); }),
            "rig.bonemap.json: fk_switches[0].vlaue: is not a known setting");
}

TEST(BoneMapJson, TheBlenderAddonsExportLoads) {
  // op_export_gltf.py writes format, version and the joints that are set, nothing else.
  const json document = json::parse(R"({"format": "gesturegen-bonemap", "version": 1, "joints": {
      "spine": "spine", "neck": "neck", "l_shoulder": "upper_arm.L", "l_elbow": "forearm.L",
      "l_wrist": "hand.L", "r_shoulder": "upper_arm.R", "r_elbow": "forearm.R", "r_wrist": "hand.R"}})");
  EXPECT_EQ(*parse_bone_map(document, "bonemap.json").joints[ted10::kLeftElbow], "forearm.L");
}

}  // namespace
}  // namespace gesturegen
