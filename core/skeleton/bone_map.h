#pragma once
// Bone maps (shared by BVH import in core/data and retargeting in retarget/): which rig joint sits
// at each ted10 joint (DESIGN §8).
//   {"format": "gesturegen-bonemap", "version": 1, "joints": {"spine": NAME, "neck": NAME,
//    "nose": NAME|null, "head": NAME|null, "l_shoulder": …, "l_elbow": …, "l_wrist": …,
//    "r_shoulder": …, "r_elbow": …, "r_wrist": …}}        (assets_schema/bonemap.schema.json)
// NAME is a rig joint name or "#<index>" for rigs whose joints have no names. "l_" is the
// character's own left (ted10 joints 4–6).
//
// What each ted10 joint means on a rig (docs/retargeting.md has the table per rig family):
//   spine      the LOWEST spine joint above the hips whose chain reaches the neck (Mixamo "Spine",
//              Unreal "spine_01", SMPL-X "spine1", CMU "LowerBack", Rigify "DEF-spine.001").
//              The TED dataset's spine joint is the body centre near the lower spine; mapping it
//              to the hips/pelvis instead would swing the legs with the torso. Only when a rig
//              has no spine bone at all is the hips/pelvis used.
//   neck       the joint at the base of the neck (head of the neck bone).
//   head/nose  the bone that carries the head ("Head"); nose is normally null.
//   l_shoulder the SHOULDER JOINT where the upper arm starts, i.e. the head of the upper-arm bone
//              (Mixamo "LeftArm", Bandai "UpperArm_L", SMPL-X "left_shoulder", Unreal
//              "upperarm_l") — never the clavicle (Mixamo "LeftShoulder", Bandai "Shoulder_L",
//              SMPL-X "left_collar", Unreal "clavicle_l").
//   l_elbow    the head of the forearm bone; l_wrist the head of the hand bone.
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/skeleton/ted10.h"

namespace gesturegen {

constexpr int kBoneMapFormatVersion = 1;

// A control rig's part (bone_map_control_names()) → the control bone keyed for it.
using ControlMap = std::map<std::string, std::string>;

// A custom property set and keyed for the animation so a limb follows its FK controls.
struct FkSwitch {
  std::string bone, property;
  double value = 1;
};

struct BoneMap {
  // ted10 joint index → rig joint name; nose and head may be absent.
  std::array<std::optional<std::string>, ted10::kJointCount> joints;
  // Control rigs only (empty otherwise): "controls" and "fk_switches" of the file. The joints then
  // name the deform bones, which the controls are solved for.
  ControlMap controls;
  std::vector<FkSwitch> fk_switches;

  const std::optional<std::string>& operator[](int ted10_joint) const { return joints[ted10_joint]; }
};

// The parts a control rig's "controls" may name: spine, neck, head, l_clavicle, l_shoulder,
// l_elbow, l_wrist, r_clavicle, r_shoulder, r_elbow, r_wrist.
const std::vector<std::string>& bone_map_control_names();

// True for the ted10 joints every bone map must name (all but nose and head).
bool bone_map_joint_required(int ted10_joint);

// Parses / validates a bone-map document. Throws InputError(source, "joints.<name>", …) for a
// missing required joint, an unknown joint key, a name that is not a non-empty string, or one
// rig joint mapped to two ted10 joints; InputError(source, "controls.<part>" / "fk_switches[i]…")
// for an unknown part, a name that is not a non-empty string or a switch without bone, property
// and numeric value.
BoneMap parse_bone_map(const nlohmann::json& document, const std::string& source);
nlohmann::json bone_map_to_json(const BoneMap& map);

BoneMap read_bone_map(const std::filesystem::path& path);  // throws InputError
void write_bone_map(const std::filesystem::path& path, const BoneMap& map);  // atomic

// Built-in presets by name: "mixamo" (names with the "mixamorig:" prefix), "mixamo-unprefixed",
// "rigify" (deform bones, DEF-, with the controls and IK/FK switches of a generated Rigify rig),
// "unreal" (UE4/UE5 mannequin), "default" (our bundled rig,
// assets/rigs/default.glb). Throws InputError("bone map preset", name, …) for an unknown name.
std::vector<std::string> bone_map_preset_names();
BoneMap bone_map_preset(const std::string& name);

// Finds the ted10 joints among `joint_names` by name variants (Mixamo with or without the
// "mixamorig:" prefix, Rigify DEF-, Unreal mannequin, BEAT/SMPL-X, Bandai "UpperArm_L", CMU,
// case, separator and side-marker variants: L_, _L, .L, Left, left_). Throws InputError(source,
// "joints", …) listing every required joint it could not find.
BoneMap detect_bone_map(const std::vector<std::string>& joint_names, const std::string& source);

}  // namespace gesturegen
