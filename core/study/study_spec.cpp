#include "core/study/study_spec.h"

#include <regex>
#include <set>

#include "core/common/json_file.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_known_keys.h"

namespace gesturegen::study {

namespace fs = std::filesystem;
using nlohmann::json;

int StudySpec::condition_index(const std::string& name) const {
  for (std::size_t i = 0; i < conditions.size(); ++i)
    if (conditions[i].name == name) return static_cast<int>(i);
  return -1;
}

bool StudySpec::has_e_div() const {
  for (const StudyCondition& condition : conditions)
    if (!condition.e_div) return false;
  return !conditions.empty();
}

namespace {

const json& required(const json& object, const char* key, const std::string& source, const std::string& where) {
  if (!object.contains(key)) throw InputError(source, where.empty() ? key : where + "." + key, "is missing");
  return object.at(key);
}

std::string string_field(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_string() || value.get<std::string>().empty())
    throw InputError(source, field, "must be a non-empty string");
  return value.get<std::string>();
}

fs::path resolve(const fs::path& base_dir, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() || base_dir.empty() ? p : base_dir / p;
}

}  // namespace

StudySpec parse_study_spec(const json& document, const std::string& source, const fs::path& base_dir) {
  if (!document.is_object()) throw InputError(source, "", "is not a JSON object");
  const JsonFields fields(document, source, "");
  check_format(fields, "gesturegen-study", kStudyFormatVersion);
  // Every key study_spec_to_json and `gesturegen study prepare` have written.
  refuse_unknown_keys(document,
                      {"format", "version", "audio", "transcript", "conditions", "character", "bonemap", "stickman",
                       "resolution", "engine", "fps", "seed"},
                      source, "");

  StudySpec spec;
  spec.audio = resolve(base_dir, string_field(required(document, "audio", source, ""), source, "audio"));
  if (document.contains("transcript"))
    spec.transcript = resolve(base_dir, string_field(document["transcript"], source, "transcript"));

  const json& conditions = required(document, "conditions", source, "");
  if (!conditions.is_array()) throw InputError(source, "conditions", "must be an array");
  if (conditions.size() < 2) throw InputError(source, "conditions", "needs at least two conditions to compare");
  static const std::regex kName("[A-Za-z0-9][A-Za-z0-9_.-]{0,63}");
  std::set<std::string> names;
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    const std::string where = "conditions[" + std::to_string(i) + "]";
    const json& entry = conditions[i];
    if (!entry.is_object()) throw InputError(source, where, "must be an object with name and clip");
    refuse_unknown_keys(entry, {"name", "clip", "label", "e_div"}, source, where);
    StudyCondition condition;
    condition.name = string_field(required(entry, "name", source, where), source, where + ".name");
    if (!std::regex_match(condition.name, kName))
      throw InputError(source, where + ".name",
                       "'" + condition.name + "' must be letters, digits, '_', '-' or '.' (it names files), at most 64");
    if (!names.insert(condition.name).second)
      throw InputError(source, where + ".name", "'" + condition.name + "' is used by another condition");
    condition.clip = resolve(base_dir, string_field(required(entry, "clip", source, where), source, where + ".clip"));
    condition.label = entry.contains("label") ? string_field(entry["label"], source, where + ".label") : condition.name;
    if (entry.contains("e_div")) {
      const double e_div = JsonFields(entry, source, where).number("e_div", 0.0);
      if (e_div < 0) throw InputError(source, where + ".e_div", "must not be negative");
      condition.e_div = e_div;
    }
    spec.conditions.push_back(std::move(condition));
  }

  if (document.contains("character")) {
    const std::string character = string_field(document["character"], source, "character");
    spec.character = character == "default" ? character : resolve(base_dir, character).string();
    if (character != "default") {
      const std::string extension = fs::path(character).extension().string();
      if (extension != ".glb" && extension != ".gltf")
        throw InputError(source, "character", "must be \"default\" or a .glb/.gltf file");
    }
  }
  if (document.contains("bonemap")) {
    // "auto", a preset name, or a bone-map file (relative to the spec), as `retarget --bonemap`.
    const std::string bone_map = string_field(document["bonemap"], source, "bonemap");
    if (bone_map.empty()) throw InputError(source, "bonemap", "must be \"auto\", a preset name or a .json file");
    spec.bone_map = fs::path(bone_map).extension() == ".json" ? resolve(base_dir, bone_map).string() : bone_map;
  }
  if (document.contains("stickman")) {
    if (!document["stickman"].is_boolean()) throw InputError(source, "stickman", "must be true or false");
    spec.stickman = document["stickman"].get<bool>();
  }
  if (document.contains("resolution")) {
    const json& resolution = document["resolution"];
    if (!resolution.is_array() || resolution.size() != 2 || !resolution[0].is_number_integer() ||
        !resolution[1].is_number_integer())
      throw InputError(source, "resolution", "must be [width, height] in whole pixels");
    spec.width = resolution[0].get<int>();
    spec.height = resolution[1].get<int>();
    if (spec.width < 16 || spec.height < 16 || spec.width > 7680 || spec.height > 7680)
      throw InputError(source, "resolution", "must be between 16 and 7680 pixels each way");
    if (spec.width % 2 || spec.height % 2)
      throw InputError(source, "resolution", "must be even each way (H.264 with 4:2:0 chroma needs it)");
  }
  if (document.contains("engine")) {
    spec.engine = string_field(document["engine"], source, "engine");
    if (spec.engine != "BLENDER_WORKBENCH" && spec.engine != "BLENDER_EEVEE")
      throw InputError(source, "engine", "'" + spec.engine + "' is not BLENDER_WORKBENCH or BLENDER_EEVEE");
  }
  if (document.contains("fps")) {
    const double fps = fields.number("fps", 0.0);
    if (fps <= 0 || fps > 120) throw InputError(source, "fps", "must be in (0, 120]");
    spec.fps = fps;
  }
  if (document.contains("seed")) {
    const json& seed = document["seed"];
    if (!seed.is_number_integer() || (seed.is_number_integer() && !seed.is_number_unsigned() && seed.get<std::int64_t>() < 0))
      throw InputError(source, "seed", "must be a whole number ≥ 0");
    spec.seed = seed.get<std::uint64_t>();
  }
  return spec;
}

StudySpec read_study_spec(const fs::path& path) {
  return parse_study_spec(read_json_file(path), path.string(), fs::absolute(path).parent_path());
}

json study_spec_to_json(const StudySpec& spec) {
  json document = {{"format", "gesturegen-study"}, {"version", kStudyFormatVersion},
                   {"audio", fs::absolute(spec.audio).string()}, {"conditions", json::array()},
                   {"character", spec.character == "default" ? spec.character : fs::absolute(spec.character).string()},
                   {"bonemap", fs::path(spec.bone_map).extension() == ".json" ? fs::absolute(spec.bone_map).string()
                                                                               : spec.bone_map},
                   {"stickman", spec.stickman}, {"resolution", {spec.width, spec.height}},
                   {"engine", spec.engine}, {"seed", spec.seed}};
  if (spec.transcript) document["transcript"] = fs::absolute(*spec.transcript).string();
  if (spec.fps) document["fps"] = *spec.fps;
  for (const StudyCondition& condition : spec.conditions) {
    json entry = {{"name", condition.name}, {"clip", fs::absolute(condition.clip).string()}, {"label", condition.label}};
    if (condition.e_div) entry["e_div"] = *condition.e_div;
    document["conditions"].push_back(entry);
  }
  return document;
}

}  // namespace gesturegen::study
