#include "retarget/clip_retargeting.h"

#include <algorithm>
#include <string>

#include "core/common/input_error.h"
#include "core/data/bvh_reader.h"
#include "retarget/animation_resample.h"
#include "retarget/bone_map_choice.h"
#include "retarget/default_rig.h"
#include "retarget/gltf_rig.h"
#include "retarget/gltf_skinned_mesh.h"
#include "retarget/vrm_humanoid.h"

namespace gesturegen {

RigAsset load_rig_asset(const std::string& argument) {
  RigAsset asset;
  if (argument == "default") {
    asset.source = "the default rig";
    asset.document = default_rig_document();
    asset.declared_bone_map = bone_map_preset("default");
  } else {
    asset.source = argument;
    const std::filesystem::path path(argument);
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
    if (extension == ".bvh") {
      asset.rig = read_bvh(path).rig;
      return asset;
    }
    if (extension != ".glb" && extension != ".gltf" && extension != ".vrm")
      throw InputError(argument, "", "is not a rig file this reads (.glb, .gltf, .vrm or .bvh)");
    asset.document = read_gltf_document(path);
  }
  asset.rig = rig_from_gltf(*asset.document);
  asset.mesh = read_gltf_skinned_mesh(*asset.document, asset.rig);
  if (auto vrm = vrm_bone_map(*asset.document, asset.rig)) asset.declared_bone_map = std::move(vrm);
  return asset;
}

void check_retarget_options(const RetargetOptions& options) {
  if (options.fps && !(*options.fps > 0 && *options.fps <= 1000))
    throw InputError("--fps", std::to_string(*options.fps), "must be a positive frame rate up to 1000");
}

BoneMap choose_rig_bone_map(const RigAsset& rig, const std::string& argument) {
  if ((argument.empty() || argument == "auto") && rig.declared_bone_map) return *rig.declared_bone_map;
  return choose_bone_map(rig.rig, rig.source, argument);
}

RetargetedClip retarget_onto(const FramedPoses& poses, const RigAsset& rig, const RetargetOptions& options) {
  check_retarget_options(options);
  RetargetedClip result;
  result.bone_map = choose_rig_bone_map(rig, options.bone_map);
  const RetargetSolver solver(rig.rig, result.bone_map, rig.source);
  result.animation = solver.solve(poses);
  if (options.fps) result.animation = resample_animation(result.animation, *options.fps);
  if (options.keep_hands_out) {
    const HandClearance clearance(solver, rig.mesh.empty() ? nullptr : &rig.mesh);
    result.hands = clearance.apply(result.animation);
  }
  return result;
}

ClipOnRig retarget_clip_file(const RetargetRequest& request) {
  check_retarget_options(request.options);
  ClipOnRig out;
  out.clip = read_clip(request.clip_path);
  out.rig = load_rig_asset(request.rig_path.string());
  out.retargeted = retarget_onto(out.clip.framed_poses(), out.rig, request.options);
  return out;
}

std::string clip_animation_name(const std::filesystem::path& clip_path) {
  std::string name = clip_path.filename().string();
  for (const char* suffix : {".clip.json", ".json"}) {
    const std::string s = suffix;
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      return name.substr(0, name.size() - s.size());
  }
  return clip_path.stem().string();
}

}  // namespace gesturegen
