#pragma once
// The motion of a new dictionary entry, copied from what the user points at (docs/dictionary.md,
// "Adding an entry"): a ted10 clip (*.clip.json, 15 fps, either coordinate frame), a BVH file
// (imported as `gesturegen import-bvh` imports it: its bone map or the joint names, the body's own
// up and facing over the whole file, resampled to 15 fps), or direction vectors at 15 fps handed in
// (the Blender add-on's Action). The frame range and the stroke count frames of the motion as
// given: the BVH's own rate, the clip's 15 fps.
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/skeleton/bone_map.h"
#include "core/skeleton/pose_sequence.h"

namespace gesturegen {

struct FrameRange {
  int begin = 0, end = 0;  // end exclusive
};

// "120:165" → {120, 165}. InputError("--frames", "", …) for anything else or end ≤ begin.
FrameRange parse_frame_range(const std::string& text, const std::string& who = "--frames");

struct EntryMotionRequest {
  std::optional<FrameRange> frames;    // nullopt: the whole motion
  std::optional<int> stroke;           // nullopt: default_stroke of the cut motion
  std::optional<BoneMap> bone_map;     // BVH only; nullopt: the joint names decide
  std::string bone_map_source;         // where bone_map came from, for the provenance
};

struct EntryMotion {
  PoseSequence dir_vecs;  // dataset frame, 15 fps, the range only
  int stroke = 0;         // frame of dir_vecs
  nlohmann::json source;  // {"file", "kind", "frames": [a, b], "stroke", "fps"[, "bone_map"]}
};

// The frame of the motion where the four arm bones are farthest from where they are in its first
// frame: the gesture's apex, a stroke frame for an entry added without one.
int default_stroke(const PoseSequence& dir_vecs);

// By the file's ending: .bvh, else a clip. InputError naming the file and the option at fault
// ("--frames", "--stroke", "--bonemap") for a range outside the motion, fewer than
// kMinEntryFrames frames at 15 fps, a stroke outside the range, a bone map the BVH does not fit.
EntryMotion entry_motion_from_file(const std::filesystem::path& path, const EntryMotionRequest& request);

// Direction vectors at 15 fps in the dataset frame (checked as a clip's are); `source` is kept
// as the entry's provenance and `who` names the motion in errors.
EntryMotion entry_motion_from_dir_vecs(PoseSequence dir_vecs, const EntryMotionRequest& request,
                                       nlohmann::json source, const std::string& who);

}  // namespace gesturegen
