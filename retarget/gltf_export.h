#pragma once
// glTF export of a retargeted clip: the input rig's asset, unchanged, plus one animation
// appended last, named after the clip. It has one LINEAR rotation channel per joint the
// retargeting moves; keyframe k is at k / fps seconds.
#include <filesystem>
#include <optional>
#include <string>

#include "core/data/clip.h"
#include "retarget/gltf_document.h"
#include "retarget/retarget_solver.h"

namespace gesturegen {

// Appends `animation` (joints index `rig`, which came from `document`) as glTF animation `name`.
// A node it animates that carries a matrix gets it split into TRS, since glTF forbids animating
// matrix nodes. Returns the new animation's index.
int append_gltf_animation(GltfDocument& document, const Rig& rig, const JointAnimation& animation,
                          const std::string& name);

struct RetargetRequest {
  std::filesystem::path clip_path;
  std::filesystem::path rig_path;       // .glb or .gltf with a skin
  std::filesystem::path out_path;       // .glb or .gltf
  std::string bone_map = "auto";        // "auto", a preset name or a bone-map JSON path
  std::optional<double> fps;            // output keyframe rate; the clip's when absent
  std::string name;                     // animation name; the clip file's stem when empty
};

struct RetargetResult {
  int animated_joints = 0;
  Eigen::Index keyframes = 0;
  double fps = 0;
  std::string animation_name;
};

// Reads, retargets, writes (atomically). Throws InputError for any bad input.
RetargetResult retarget_clip_to_gltf(const RetargetRequest& request);

// The animation name for a clip file: "talk.clip.json" → "talk".
std::string clip_animation_name(const std::filesystem::path& clip_path);

}  // namespace gesturegen
