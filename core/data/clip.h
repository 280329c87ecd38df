#pragma once
// A gesture clip: ted10 direction vectors at a frame rate, in a named coordinate frame, with the
// speech it belongs to and where it came from. On disk it is `*.clip.json`
// (assets_schema/clip.schema.json):
//   {"format": "gesturegen-clip", "version": 1, "fps": 15, "skeleton": "ted10",
//    "frame": "dataset", "dir_vecs": [[[x,y,z] × 9] × frames],
//    "audio": {"path": "...", "offset_s": 0}, "transcript": [{"word","start","end"}],
//    "provenance": {"model": ..., "config": ..., "seed": ..., "memory_mode": ..., "inputs": ...}}
// Only the first six fields are required; a key not listed here is refused (provenance is free-form).
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/skeleton/coordinate_frame.h"
#include "core/skeleton/framed_poses.h"
#include "core/skeleton/pose_sequence.h"
#include "core/text/timed_word.h"

namespace gesturegen {

constexpr int kClipFormatVersion = 1;

struct AudioReference {
  std::string path;     // as written in the clip; relative paths are relative to the clip file
  double offset_s = 0;  // the clip's frame 0 plays at this time of the audio, in seconds
};

struct Clip {
  double fps = 15.0;
  std::string skeleton = "ted10";
  CoordinateFrame frame = CoordinateFrame::Dataset;
  PoseSequence dir_vecs;  // frames × 27, unit vectors in `frame`
  std::optional<AudioReference> audio;
  std::optional<Transcript> transcript;
  nlohmann::json provenance = nlohmann::json::object();

  Eigen::Index frame_count() const { return dir_vecs.rows(); }
  double duration_s() const { return static_cast<double>(dir_vecs.rows()) / fps; }
  // The vectors with their frame and rate, as retargeting takes them.
  FramedPoses framed_poses() const { return {dir_vecs, frame, fps}; }
};

// Parses and validates a clip document. `source` names it in error messages (usually the path).
// Throws InputError naming the field and the problem for anything that is not a valid clip:
// wrong format or version, a skeleton other than ted10, a bad frame name, no frames, a frame
// without 9 vectors of 3 finite numbers, a vector that is not of unit length (±5 %, rescaled to
// exactly 1 on reading), a non-positive fps, transcript times that run backwards.
Clip parse_clip(const nlohmann::json& document, const std::string& source);
Clip read_clip(const std::filesystem::path& path);

// Serialises a clip; write_clip writes atomically (temp file, then rename).
nlohmann::json clip_to_json(const Clip& clip);
void write_clip(const std::filesystem::path& path, const Clip& clip);

// The clip's file name without ".clip.json" (or ".json"): take.clip.json → "take".
std::string clip_stem(const std::filesystem::path& clip_path);

// A file that belongs beside a clip: take.clip.json (or take.json) with suffix ".wav" →
// take.wav in the same folder (the voice's speech, a recognised transcript ".words.json").
std::filesystem::path file_beside_clip(const std::filesystem::path& clip_path, const std::string& suffix);

// Validates a dir-vec array handed in from outside (Python, another reader) the same way the
// clip reader does: finite, non-zero, unit within ±5 %; rescales to exactly unit length.
// `field` names the array in messages ("entries[2].dir_vecs[12][3]: …").
void validate_dir_vecs(PoseSequence& dir_vecs, const std::string& source, const std::string& field = "dir_vecs");

// The clip's "dir_vecs" array, read and checked as above, and written: the one form every
// gesturegen file that holds ted10 motion uses (clips, gesture dictionaries).
PoseSequence parse_dir_vecs(const nlohmann::json& frames, const std::string& source, const std::string& field);
nlohmann::json dir_vecs_to_json(const PoseSequence& dir_vecs);

}  // namespace gesturegen
