#pragma once
// A user-study spec (`*.study.json`, assets_schema/study.schema.json): the speech, the clip of
// each condition for it, and how to render. Paths are resolved against the spec file's folder
// on reading, so the rest of the program sees absolute (or caller-relative) paths only.
//   {"format": "gesturegen-study", "version": 1, "audio": WAV, "transcript": T?,
//    "conditions": [{"name": N, "clip": CLIP, "label": L?, "e_div": E?}…],
//    "character": "default" | PATH, "bonemap": "auto" | PRESET | MAP.json, "stickman": bool, "resolution": [W, H],
//    "engine": "BLENDER_WORKBENCH" | "BLENDER_EEVEE", "fps": F?, "seed": S?}
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gesturegen::study {

constexpr int kStudyFormatVersion = 1;

struct StudyCondition {
  std::string name;              // unique, [A-Za-z0-9][A-Za-z0-9_.-]*: used in file names
  std::filesystem::path clip;    // resolved
  std::string label;             // for reports; defaults to name
  std::optional<double> e_div;   // the paper's e_div score of this condition, if known
};

struct StudySpec {
  std::filesystem::path audio;                     // resolved
  std::optional<std::filesystem::path> transcript; // resolved
  std::vector<StudyCondition> conditions;          // ≥ 2
  std::string character = "default";               // "default" or a resolved .glb/.gltf path
  std::string bone_map = "auto";                   // for the character: "auto", a preset or a resolved .json
  bool stickman = false;
  int width = 640, height = 480;                   // pixels per condition video, both even
  std::string engine = "BLENDER_WORKBENCH";
  std::optional<double> fps;                       // frames per second; default: the clips'
  std::uint64_t seed = 0;

  // Index of the condition named `name`, or −1.
  int condition_index(const std::string& name) const;
  // True when every condition has an e_div score.
  bool has_e_div() const;
};

// Parses and validates; `source` names the document in errors and `base_dir` resolves relative
// paths. Throws InputError(source, field, problem) for a wrong format/version, a missing or
// mistyped field, fewer than two conditions, a duplicate or unusable condition name, an odd or
// non-positive resolution, an unknown engine, a non-positive fps, a negative seed or e_div.
// Files are not opened here (a spec may be written before its clips exist).
StudySpec parse_study_spec(const nlohmann::json& document, const std::string& source,
                           const std::filesystem::path& base_dir);
StudySpec read_study_spec(const std::filesystem::path& path);

// The spec as JSON with every path absolute: what a study folder keeps as DIR/study.json.
nlohmann::json study_spec_to_json(const StudySpec& spec);

}  // namespace gesturegen::study
