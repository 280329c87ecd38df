#include "core/skeleton/bone_map.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "core/common/json_file.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_known_keys.h"

namespace gesturegen {

using nlohmann::json;

const std::vector<std::string>& bone_map_control_names() {
  static const std::vector<std::string> names = {"spine",     "neck",       "head",    "l_clavicle",
                                                 "l_shoulder", "l_elbow",   "l_wrist", "r_clavicle",
                                                 "r_shoulder", "r_elbow",   "r_wrist"};
  return names;
}

bool bone_map_joint_required(int ted10_joint) {
  return ted10_joint != ted10::kNose && ted10_joint != ted10::kHead;
}

// ---------------------------------------------------------------------------------------------
// JSON

BoneMap parse_bone_map(const json& document, const std::string& source) {
  if (!document.is_object()) throw InputError(source, "", "is not a JSON object");
  check_format(JsonFields(document, source, ""), "gesturegen-bonemap", kBoneMapFormatVersion);
  // Every key bone_map_to_json and the Blender add-on's export have written.
  refuse_unknown_keys(document, {"format", "version", "joints", "controls", "fk_switches"}, source, "");
  auto joints = document.find("joints");
  if (joints == document.end()) throw InputError(source, "joints", "is missing");
  if (!joints->is_object())
    throw InputError(source, "joints", "must be an object of ted10 joint name → rig joint name");

  BoneMap map;
  for (auto it = joints->begin(); it != joints->end(); ++it) {
    const std::string field = "joints." + it.key();
    const int joint = ted10::joint_index(it.key());
    if (joint < 0)
      throw InputError(source, field,
                       "is not a ted10 joint (expected spine, neck, nose, head, l_shoulder, "
                       "l_elbow, l_wrist, r_shoulder, r_elbow, r_wrist)");
    if (it.value().is_null()) {
      if (bone_map_joint_required(joint))
        throw InputError(source, field, "must name a rig joint (only nose and head may be null)");
      continue;
    }
    if (!it.value().is_string() || it.value().get<std::string>().empty())
      throw InputError(source, field, "must be a non-empty rig joint name, \"#<index>\" or null");
    map.joints[joint] = it.value().get<std::string>();
  }
  if (auto controls = document.find("controls"); controls != document.end()) {
    if (!controls->is_object()) throw InputError(source, "controls", "must be an object of part → control bone name");
    const auto& parts = bone_map_control_names();
    for (auto it = controls->begin(); it != controls->end(); ++it) {
      if (std::find(parts.begin(), parts.end(), it.key()) == parts.end())
        throw InputError(source, "controls." + it.key(),
                         "is not a control part (expected spine, neck, head, l_clavicle, l_shoulder, l_elbow, "
                         "l_wrist, r_clavicle, r_shoulder, r_elbow, r_wrist)");
      if (!it.value().is_string() || it.value().get<std::string>().empty())
        throw InputError(source, "controls." + it.key(), "must be a non-empty control bone name");
      map.controls[it.key()] = it.value().get<std::string>();
    }
  }
  if (auto switches = document.find("fk_switches"); switches != document.end()) {
    if (!switches->is_array()) throw InputError(source, "fk_switches", "must be an array");
    for (size_t i = 0; i < switches->size(); ++i) {
      const json& entry = (*switches)[i];
      const std::string field = "fk_switches[" + std::to_string(i) + "]";
      if (!entry.is_object() || !entry.contains("bone") || !entry["bone"].is_string() || !entry.contains("property") ||
          !entry["property"].is_string() || !entry.contains("value") || !entry["value"].is_number())
        throw InputError(source, field, "must be {\"bone\": NAME, \"property\": NAME, \"value\": NUMBER}");
      refuse_unknown_keys(entry, {"bone", "property", "value"}, source, field);
      map.fk_switches.push_back({entry["bone"].get<std::string>(), entry["property"].get<std::string>(),
                                 entry["value"].get<double>()});
    }
  }
  std::map<std::string, int> seen;
  for (int j = 0; j < ted10::kJointCount; ++j) {
    const std::string field = "joints." + std::string(ted10::joint_names()[j]);
    if (!map.joints[j]) {
      if (bone_map_joint_required(j)) throw InputError(source, field, "is missing");
      continue;
    }
    auto [where, fresh] = seen.emplace(*map.joints[j], j);
    if (!fresh)
      throw InputError(source, field,
                       "maps to \"" + *map.joints[j] + "\", which is already mapped to " +
                           std::string(ted10::joint_names()[where->second]));
  }
  return map;
}

json bone_map_to_json(const BoneMap& map) {
  json joints = json::object();
  for (int j = 0; j < ted10::kJointCount; ++j)
    joints[std::string(ted10::joint_names()[j])] =
        map.joints[j] ? json(*map.joints[j]) : json(nullptr);
  json document{{"format", "gesturegen-bonemap"}, {"version", kBoneMapFormatVersion}, {"joints", joints}};
  if (!map.controls.empty()) document["controls"] = map.controls;
  if (!map.fk_switches.empty()) {
    document["fk_switches"] = json::array();
    for (const FkSwitch& s : map.fk_switches)
      document["fk_switches"].push_back({{"bone", s.bone}, {"property", s.property}, {"value", s.value}});
  }
  return document;
}

BoneMap read_bone_map(const std::filesystem::path& path) {
  return parse_bone_map(read_json_file(path), path.string());
}

void write_bone_map(const std::filesystem::path& path, const BoneMap& map) {
  write_text_atomically(path, bone_map_to_json(map).dump(2) + "\n");
}

// ---------------------------------------------------------------------------------------------
// Presets

namespace {

BoneMap make_map(const std::string& prefix, const char* spine, const char* neck, const char* head,
                 const char* l_shoulder, const char* l_elbow, const char* l_wrist,
                 const char* r_shoulder, const char* r_elbow, const char* r_wrist) {
  BoneMap map;
  auto set = [&](int joint, const char* name) { map.joints[joint] = prefix + name; };
  set(ted10::kSpine, spine);
  set(ted10::kNeck, neck);
  set(ted10::kHead, head);
  set(ted10::kLeftShoulder, l_shoulder);
  set(ted10::kLeftElbow, l_elbow);
  set(ted10::kLeftWrist, l_wrist);
  set(ted10::kRightShoulder, r_shoulder);
  set(ted10::kRightElbow, r_elbow);
  set(ted10::kRightWrist, r_wrist);
  return map;
}

}  // namespace

std::vector<std::string> bone_map_preset_names() {
  return {"mixamo", "mixamo-unprefixed", "rigify", "unreal", "default"};
}

BoneMap bone_map_preset(const std::string& name) {
  if (name == "mixamo" || name == "mixamo-unprefixed")
    return make_map(name == "mixamo" ? "mixamorig:" : "", "Spine", "Neck", "Head", "LeftArm",
                    "LeftForeArm", "LeftHand", "RightArm", "RightForeArm", "RightHand");
  if (name == "rigify") {  // DEF-spine is the pelvis bone (legs hang from it); .004 neck, .006 head
    BoneMap map = make_map("DEF-", "spine.001", "spine.004", "spine.006", "upper_arm.L", "forearm.L",
                           "hand.L", "upper_arm.R", "forearm.R", "hand.R");
    // A generated rig's FK controls (Blender 3.4–5.0 Rigify: spines.basic_spine, super_head,
    // limbs.arm); its arms switch to FK with IK_FK = 1 on upper_arm_parent.
    map.controls = {{"spine", "chest"}, {"neck", "neck"}, {"head", "head"}};
    for (const char* side : {"L", "R"}) {
      const std::string s = std::string(".") + side, part = side == std::string("L") ? "l_" : "r_";
      map.controls[part + "clavicle"] = "shoulder" + s;
      map.controls[part + "shoulder"] = "upper_arm_fk" + s;
      map.controls[part + "elbow"] = "forearm_fk" + s;
      map.controls[part + "wrist"] = "hand_fk" + s;
      map.fk_switches.push_back({"upper_arm_parent" + s, "IK_FK", 1.0});
    }
    return map;
  }
  if (name == "unreal")
    return make_map("", "spine_01", "neck_01", "head", "upperarm_l", "lowerarm_l", "hand_l",
                    "upperarm_r", "lowerarm_r", "hand_r");
  if (name == "default")  // the names retarget/default_rig.cpp gives its bones
    return make_map("", "spine_01", "neck", "head", "upper_arm.L", "forearm.L", "hand.L",
                    "upper_arm.R", "forearm.R", "hand.R");
  std::string known;
  for (const auto& preset : bone_map_preset_names()) known += (known.empty() ? "" : ", ") + preset;
  throw InputError("bone map preset", name, "is not a preset (known: " + known + ")");
}

// ---------------------------------------------------------------------------------------------
// Detection by name variants

namespace {

struct ParsedName {
  int index = 0;          // into the caller's joint_names
  char side = 0;          // 'L', 'R' or 0
  std::string core;       // lower-case letters of the name without prefix, side and number
  int number = -1;        // trailing number ("spine_01" → 1, "Spine" → −1)
  bool deform = false;    // Rigify "DEF-" bone
  bool helper = false;    // Rigify "ORG-"/"MCH-" bone, never a deform bone
};

bool is_separator(char c) { return c == '_' || c == '.' || c == '-' || c == ' ' || c == '|'; }

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool starts_with_ci(const std::string& s, const std::string& prefix) {
  return s.size() >= prefix.size() && lower(s.substr(0, prefix.size())) == prefix;
}

// Splits at separators, lower→upper case changes ("LeftArm"), the end of an upper-case run
// ("LArm" → L, Arm) and letter↔digit changes ("Spine1").
std::vector<std::string> tokens(const std::string& s) {
  std::vector<std::string> out;
  std::string current;
  auto flush = [&] {
    if (!current.empty()) out.push_back(lower(current));
    current.clear();
  };
  for (size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (is_separator(s[i]) || !std::isalnum(c)) {
      flush();
      continue;
    }
    if (!current.empty()) {
      const unsigned char p = static_cast<unsigned char>(current.back());
      const bool next_lower = i + 1 < s.size() && std::islower(static_cast<unsigned char>(s[i + 1]));
      if ((std::islower(p) && std::isupper(c)) || (std::isdigit(p) != 0) != (std::isdigit(c) != 0) ||
          (std::isupper(p) && std::isupper(c) && next_lower))
        flush();
    }
    current.push_back(static_cast<char>(c));
  }
  flush();
  return out;
}

ParsedName parse_name(const std::string& original, int index) {
  ParsedName parsed;
  parsed.index = index;
  std::string s = original;
  if (auto colon = s.rfind(':'); colon != std::string::npos) s = s.substr(colon + 1);  // mixamorig:
  if (starts_with_ci(s, "def-")) {
    parsed.deform = true;
    s = s.substr(4);
  } else if (starts_with_ci(s, "org-") || starts_with_ci(s, "mch-")) {
    parsed.helper = true;
    s = s.substr(4);
  }
  if (starts_with_ci(s, "cc_base_")) s = s.substr(8);  // Reallusion Character Creator
  std::vector<std::string> parts = tokens(s);
  // 3ds Max biped "Bip01 L UpperArm": drop the "bip" + number tokens.
  if (parts.size() >= 2 && parts[0] == "bip" && std::isdigit(static_cast<unsigned char>(parts[1][0])))
    parts.erase(parts.begin(), parts.begin() + 2);
  std::vector<std::string> rest;
  for (const auto& part : parts) {
    if (!parsed.side && (part == "l" || part == "left")) {
      parsed.side = 'L';
    } else if (!parsed.side && (part == "r" || part == "right")) {
      parsed.side = 'R';
    } else {
      rest.push_back(part);
    }
  }
  // "leftarm", "rightforearm" written without case or separator.
  if (!parsed.side && !rest.empty()) {
    for (auto [word, side] : {std::pair{"left", 'L'}, std::pair{"right", 'R'}}) {
      const std::string w = word;
      if (rest[0].size() > w.size() && rest[0].compare(0, w.size(), w) == 0) {
        parsed.side = side;
        rest[0] = rest[0].substr(w.size());
        break;
      }
    }
  }
  if (!rest.empty() && std::isdigit(static_cast<unsigned char>(rest.back()[0]))) {
    parsed.number = std::stoi(rest.back().substr(0, 6));
    rest.pop_back();
  }
  for (const auto& part : rest) parsed.core += part;
  return parsed;
}

bool core_in(const ParsedName& name, std::initializer_list<const char*> cores) {
  for (const char* core : cores)
    if (name.core == core) return true;
  return false;
}

const std::initializer_list<const char*> kClavicleCores = {"clavicle", "collar", "collarbone"};
const std::initializer_list<const char*> kUpperArmCores = {"arm", "upperarm", "uparm", "humerus"};
const std::initializer_list<const char*> kForearmCores = {"forearm", "lowerarm", "elbow", "lowarm"};
const std::initializer_list<const char*> kHandCores = {"hand", "wrist"};

// The candidate with the lowest trailing number ("Spine" before "Spine1" before "Spine2").
const ParsedName* lowest(const std::vector<const ParsedName*>& candidates) {
  const ParsedName* best = nullptr;
  for (const ParsedName* c : candidates)
    if (!best || c->number < best->number) best = c;
  return best;
}

template <typename Pred>
std::vector<const ParsedName*> select(const std::vector<ParsedName>& names, Pred pred) {
  std::vector<const ParsedName*> out;
  for (const auto& name : names)
    if (pred(name)) out.push_back(&name);
  return out;
}

}  // namespace

BoneMap detect_bone_map(const std::vector<std::string>& joint_names, const std::string& source) {
  std::vector<ParsedName> all;
  for (size_t i = 0; i < joint_names.size(); ++i)
    all.push_back(parse_name(joint_names[i], static_cast<int>(i)));
  // A Rigify rig carries ORG-/MCH- and control bones beside its deform bones: only the DEF-
  // chain is skinned, so look only there when the rig has one.
  const bool has_deform = std::any_of(all.begin(), all.end(), [](auto& n) { return n.deform; });
  std::vector<ParsedName> names;
  for (const auto& n : all)
    if ((!has_deform || n.deform) && !n.helper) names.push_back(n);

  BoneMap map;
  auto assign = [&](int joint, const ParsedName* name) {
    if (name) map.joints[joint] = joint_names[name->index];
  };

  // Centre line.
  auto centre = [&](std::initializer_list<const char*> cores) {
    return select(names, [&](const ParsedName& n) { return n.side == 0 && core_in(n, cores); });
  };
  const auto spines = centre({"spine"});
  const auto necks = centre({"neck"});
  const bool rigify_layout = necks.empty() &&
      std::any_of(spines.begin(), spines.end(), [](auto* n) { return n->number == 4; }) &&
      std::any_of(spines.begin(), spines.end(), [](auto* n) { return n->number == 6; });
  if (rigify_layout) {  // spine = pelvis bone, .001–.003 spine, .004–.005 neck, .006 head
    for (const ParsedName* n : spines) {
      if (n->number == 1) assign(ted10::kSpine, n);
      if (n->number == 4) assign(ted10::kNeck, n);
      if (n->number == 6) assign(ted10::kHead, n);
    }
  } else {
    const auto lower_backs = centre({"lowerback", "abdomen", "abdomenlower"});
    if (!lower_backs.empty()) assign(ted10::kSpine, lowest(lower_backs));
    else if (!spines.empty()) assign(ted10::kSpine, lowest(spines));
    else assign(ted10::kSpine, lowest(centre({"hips", "hip", "pelvis"})));
    assign(ted10::kNeck, lowest(necks));
    assign(ted10::kHead, lowest(centre({"head"})));
  }
  assign(ted10::kNose, lowest(centre({"nose"})));

  // Arms, per side. "shoulder" is the clavicle in Mixamo, CMU, Bandai and Rigify (which name
  // the upper arm "Arm"/"UpperArm"/"upper_arm") but the upper arm in SMPL-X/BEAT (which name the
  // clavicle "collar"), and in plain shoulder/elbow/wrist skeletons.
  for (char side : {'L', 'R'}) {
    auto sided = [&](std::initializer_list<const char*> cores) {
      return select(names, [&](const ParsedName& n) { return n.side == side && core_in(n, cores); });
    };
    const auto clavicles = sided(kClavicleCores);
    auto upper_arms = sided(kUpperArmCores);
    if (!clavicles.empty() || upper_arms.empty()) {
      auto shoulders = sided({"shoulder"});
      upper_arms.insert(upper_arms.end(), shoulders.begin(), shoulders.end());
    }
    const bool left = side == 'L';
    assign(left ? ted10::kLeftShoulder : ted10::kRightShoulder, lowest(upper_arms));
    assign(left ? ted10::kLeftElbow : ted10::kRightElbow, lowest(sided(kForearmCores)));
    assign(left ? ted10::kLeftWrist : ted10::kRightWrist, lowest(sided(kHandCores)));
  }

  std::string missing;
  for (int j = 0; j < ted10::kJointCount; ++j)
    if (bone_map_joint_required(j) && !map.joints[j])
      missing += (missing.empty() ? "" : ", ") + std::string(ted10::joint_names()[j]);
  if (!missing.empty()) {
    std::string listed;
    for (size_t i = 0; i < joint_names.size() && i < 40; ++i)
      listed += (i ? ", " : "") + joint_names[i];
    if (joint_names.size() > 40) listed += ", …";
    throw InputError(source, "joints",
                     "could not find the rig joints for " + missing +
                         " by name; give a bone map (--bonemap FILE.json, DESIGN §8). Rig joints: " +
                         (listed.empty() ? "(none)" : listed));
  }
  // Two ted10 joints on one rig joint would animate it twice; no real rig is named that way.
  std::set<std::string> used;
  for (const auto& joint : map.joints)
    if (joint && !used.insert(*joint).second)
      throw InputError(source, "joints", "the rig joint \"" + *joint + "\" matched two ted10 joints");
  return map;
}

}  // namespace gesturegen
