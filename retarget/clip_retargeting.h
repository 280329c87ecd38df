#pragma once
// The one path every export takes — glTF (retarget), BVH (export-bvh), EXR (export-texture), FBX
// (export-fbx, through glTF) and the Python module's retarget():
//   clip → rig → bone map → solve → resample to the output rate → hands kept out of the torso.
// Each exporter only writes the resulting JointAnimation in its own format.
//
// Time: the solve runs at the clip's rate (frame k at k / clip fps seconds); the animation is then
// slerp-resampled to `fps` over the same span (retarget/animation_resample.h), and the hands are
// cleared on the output frames, so what is keyed is what was checked.
#include <filesystem>
#include <optional>
#include <string>

#include "core/data/clip.h"
#include "core/skeleton/bone_map.h"
#include "core/skeleton/framed_poses.h"
#include "core/skeleton/rig.h"
#include "retarget/gltf_document.h"
#include "retarget/hand_clearance.h"
#include "retarget/retarget_solver.h"
#include "retarget/skinned_mesh.h"

namespace gesturegen {

// A rig with what retargeting can use beside its joints.
struct RigAsset {
  Rig rig;
  std::string source;                        // names the rig in messages (its path)
  std::optional<GltfDocument> document;      // glTF rigs: the asset the glTF exporter appends to
  SkinnedMesh mesh;                          // the skin's mesh at rest; empty for BVH / bare skeletons
  std::optional<BoneMap> declared_bone_map;  // the rig's own table (VRM humanoid, the default preset)
};

// "default": the bundled character (retarget/default_rig.h: default_rig_document, skeleton and mesh);
// otherwise a rig file: .glb / .gltf / .vrm (the largest skin and its mesh) or .bvh (skeleton
// only). Throws InputError naming the file.
RigAsset load_rig_asset(const std::string& argument);

struct RetargetOptions {
  std::string bone_map = "auto";  // "auto" (the rig's own table, else by name), a preset, or a JSON path
  std::optional<double> fps;      // output keyframe rate, (0, 1000]; the clip's when absent
  bool keep_hands_out = true;     // retarget/hand_clearance.h; --no-body-collision turns it off
};

// Throws InputError("--fps", …) for a rate outside (0, 1000].
void check_retarget_options(const RetargetOptions& options);

// The bone map retargeting uses on this rig for the --bonemap argument.
BoneMap choose_rig_bone_map(const RigAsset& rig, const std::string& argument);

struct RetargetedClip {
  BoneMap bone_map;
  JointAnimation animation;   // local rotations at the output rate
  HandClearanceReport hands;  // all zero when keep_hands_out is off
};

// Throws InputError for a bone map that does not fit or a rig that cannot hold a humanoid.
RetargetedClip retarget_onto(const FramedPoses& poses, const RigAsset& rig, const RetargetOptions& options);

// What every clip exporter is asked: which clip, onto which rig, written where, how.
struct RetargetRequest {
  std::filesystem::path clip_path;
  std::filesystem::path rig_path = "default";  // "default" or a rig file (load_rig_asset)
  std::filesystem::path out_path;
  RetargetOptions options;
  std::string name;                            // animation name; the clip file's stem when empty
};

// The clip, the rig and the retargeted animation: what each exporter then writes out.
struct ClipOnRig {
  Clip clip;
  RigAsset rig;
  RetargetedClip retargeted;
};

// Reads the request's clip and rig and retargets (the shared part of every export). Throws
// InputError for any bad input.
ClipOnRig retarget_clip_file(const RetargetRequest& request);

// The animation name for a clip file: "talk.clip.json" → "talk".
std::string clip_animation_name(const std::filesystem::path& clip_path);

}  // namespace gesturegen
