#pragma once
// glTF export of a retargeted clip: the input rig's asset, unchanged, plus one animation
// appended last, named after the clip. It has one LINEAR rotation channel per joint the
// retargeting moves; keyframe k is at k / fps seconds.
#include <filesystem>
#include <string>

#include "core/data/clip.h"
#include "retarget/clip_retargeting.h"
#include "retarget/gltf_document.h"
#include "retarget/retarget_solver.h"

namespace gesturegen {

// Appends `animation` (joints index `rig`, which came from `document`) as glTF animation `name`.
// A node it animates that carries a matrix gets it split into TRS, since glTF forbids animating
// matrix nodes. Returns the new animation's index.
int append_gltf_animation(GltfDocument& document, const Rig& rig, const JointAnimation& animation,
                          const std::string& name);

struct RetargetResult {
  int animated_joints = 0;
  Eigen::Index keyframes = 0;
  double fps = 0;
  std::string animation_name;
  HandClearanceReport hands;
};

// Retargets (retarget_clip_file) onto a glTF rig ("default" or .glb/.gltf/.vrm) and writes the rig
// with the animation appended, .glb (.vrm) or .gltf by out_path's extension, atomically. Throws
// InputError for any bad input.
RetargetResult retarget_clip_to_gltf(const RetargetRequest& request);

}  // namespace gesturegen
