#include "core/data/clip.h"

#include <cmath>

#include "core/common/json_file.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_known_keys.h"
#include "core/text/transcript_json.h"

namespace gesturegen {

using nlohmann::json;

namespace {

// Tolerance on the length of a stored direction vector: loose enough for float16 or 4-digit
// exports, tight enough to catch positions or unnormalised model output stored by mistake.
constexpr float kUnitLengthTolerance = 0.05f;

std::string frame_field(Eigen::Index frame, int bone, const std::string& field = "dir_vecs") {
  return field + "[" + std::to_string(frame) + "][" + std::to_string(bone) + "]";
}

const json& require(const json& document, const char* key, const std::string& source) {
  auto it = document.find(key);
  if (it == document.end()) throw InputError(source, key, "is missing");
  return *it;
}

}  // namespace

void validate_dir_vecs(PoseSequence& dir_vecs, const std::string& source, const std::string& field) {
  for (Eigen::Index f = 0; f < dir_vecs.rows(); ++f)
    for (int b = 0; b < ted10::kBoneCount; ++b) {
      auto v = bone_vector(dir_vecs, f, b);
      if (!v.allFinite()) throw InputError(source, frame_field(f, b, field), "is not a finite number");
      const float length = v.norm();
      if (std::abs(length - 1.0f) > kUnitLengthTolerance)
        throw InputError(source, frame_field(f, b, field),
                         "is not a unit direction vector (length " + std::to_string(length) + ")");
      v /= length;
    }
}

PoseSequence parse_dir_vecs(const json& frames, const std::string& source, const std::string& field) {
  if (!frames.is_array()) throw InputError(source, field, "must be a list of frames");
  if (frames.empty()) throw InputError(source, field, "has no frames");
  PoseSequence dir_vecs(static_cast<Eigen::Index>(frames.size()), ted10::kPoseDims);
  for (size_t f = 0; f < frames.size(); ++f) {
    const json& pose = frames[f];
    if (!pose.is_array() || pose.size() != ted10::kBoneCount)
      throw InputError(source, field + "[" + std::to_string(f) + "]", "must hold 9 direction vectors (ted10 bones)");
    for (int b = 0; b < ted10::kBoneCount; ++b) {
      const json& vector = pose[b];
      if (!vector.is_array() || vector.size() != 3)
        throw InputError(source, frame_field(Eigen::Index(f), b, field), "must be [x, y, z]");
      for (int c = 0; c < 3; ++c) {
        // Checked as the float it is stored as: 1e300 is a finite double but no finite float.
        if (!vector[c].is_number() || !std::isfinite(static_cast<float>(vector[c].get<double>())))
          throw InputError(source, frame_field(Eigen::Index(f), b, field), "is not a finite number");
        dir_vecs(static_cast<Eigen::Index>(f), 3 * b + c) = static_cast<float>(vector[c].get<double>());
      }
    }
  }
  validate_dir_vecs(dir_vecs, source, field);
  return dir_vecs;
}

json dir_vecs_to_json(const PoseSequence& dir_vecs) {
  json frames = json::array();
  for (Eigen::Index f = 0; f < dir_vecs.rows(); ++f) {
    json pose = json::array();
    for (int b = 0; b < ted10::kBoneCount; ++b) {
      const Eigen::Vector3f v = bone_vector(dir_vecs, f, b);
      pose.push_back({v.x(), v.y(), v.z()});
    }
    frames.push_back(std::move(pose));
  }
  return frames;
}

Clip parse_clip(const json& document, const std::string& source) {
  if (!document.is_object()) throw InputError(source, "", "is not a JSON object");
  const JsonFields fields(document, source, "");
  check_format(fields, "gesturegen-clip", kClipFormatVersion);
  // Every key clip_to_json, Python's write_clip and scripts/export_ted.py have written; provenance
  // is free-form (each tool that makes clips says where they came from in its own words).
  refuse_unknown_keys(document,
                      {"format", "version", "fps", "skeleton", "frame", "dir_vecs", "audio", "transcript", "provenance"},
                      source, "");

  Clip clip;
  clip.fps = fields.required_number("fps");
  if (clip.fps <= 0) throw InputError(source, "fps", "must be positive");

  const json& skeleton = require(document, "skeleton", source);
  if (skeleton != "ted10")
    throw InputError(source, "skeleton", "is " + skeleton.dump() + "; only \"ted10\" is supported");
  clip.skeleton = "ted10";

  const json& frame = require(document, "frame", source);
  const auto parsed_frame = frame.is_string() ? parse_frame_name(frame.get<std::string>()) : std::nullopt;
  if (!parsed_frame) throw InputError(source, "frame", "must be \"dataset\" or \"gltf\", found " + frame.dump());
  clip.frame = *parsed_frame;

  clip.dir_vecs = parse_dir_vecs(require(document, "dir_vecs", source), source, "dir_vecs");

  if (auto it = document.find("audio"); it != document.end() && !it->is_null()) {
    if (!it->is_object() || !it->contains("path") || !(*it)["path"].is_string())
      throw InputError(source, "audio", "must be an object with a \"path\" string");
    refuse_unknown_keys(*it, {"path", "offset_s"}, source, "audio");
    AudioReference audio{(*it)["path"].get<std::string>(), 0.0};
    audio.offset_s = JsonFields(*it, source, "audio").number("offset_s", 0.0);
    clip.audio = audio;
  }
  if (auto it = document.find("transcript"); it != document.end() && !it->is_null())
    // One transcript reader for every file that holds one: the text front end's JSON form.
    clip.transcript = parse_transcript_json(it->dump(), source + " transcript");
  if (auto it = document.find("provenance"); it != document.end() && !it->is_null()) {
    if (!it->is_object()) throw InputError(source, "provenance", "must be an object");
    clip.provenance = *it;
  }
  return clip;
}

Clip read_clip(const std::filesystem::path& path) {
  return parse_clip(read_json_file(path), path.string());
}

json clip_to_json(const Clip& clip) {
  json frames = dir_vecs_to_json(clip.dir_vecs);
  json document = {{"format", "gesturegen-clip"}, {"version", kClipFormatVersion},
                   {"fps", clip.fps}, {"skeleton", clip.skeleton},
                   {"frame", std::string(frame_name(clip.frame))}, {"dir_vecs", std::move(frames)}};
  if (clip.audio) document["audio"] = {{"path", clip.audio->path}, {"offset_s", clip.audio->offset_s}};
  if (clip.transcript) {
    document["transcript"] = json::parse(transcript_to_json_text(*clip.transcript, "transcript"));
  }
  if (!clip.provenance.empty()) document["provenance"] = clip.provenance;
  return document;
}

std::string clip_stem(const std::filesystem::path& clip_path) {
  std::string name = clip_path.filename().string();
  for (const std::string ending : {".clip.json", ".json"})
    if (name.size() > ending.size() && name.compare(name.size() - ending.size(), std::string::npos, ending) == 0) {
      name.resize(name.size() - ending.size());
      break;
    }
  return name;
}

std::filesystem::path file_beside_clip(const std::filesystem::path& clip_path, const std::string& suffix) {
  return clip_path.parent_path() / (clip_stem(clip_path) + suffix);
}

void write_clip(const std::filesystem::path& path, const Clip& clip) {
  write_text_atomically(path, clip_to_json(clip).dump() + "\n");
}

}  // namespace gesturegen
