#include "core/data/bvh_import.h"

#include <cmath>

#include "core/common/input_error.h"
#include "core/common/input_limits.h"

namespace gesturegen {

namespace {

struct ResolvedMap {
  std::array<int, ted10::kJointCount> joint{};  // BVH joint index, −1 when not mapped
};

ResolvedMap resolve(const BvhMotion& motion, const BoneMap& map, const std::string& source) {
  ResolvedMap resolved;
  std::string missing;
  for (int j = 0; j < ted10::kJointCount; ++j) {
    resolved.joint[j] = -1;
    const auto& name = map.joints[j];
    if (!name) {
      if (j != ted10::kNose && j != ted10::kHead) missing += (missing.empty() ? "" : ", ") + std::string(ted10::joint_names()[j]);
      continue;
    }
    resolved.joint[j] = motion.joint_index(*name);
    if (resolved.joint[j] < 0)
      throw InputError(source, "bone map joints." + std::string(ted10::joint_names()[j]),
                       "names \"" + *name + "\", which is not a joint of this BVH");
  }
  if (!missing.empty()) throw InputError(source, "bone map", "does not name the required joints " + missing);
  return resolved;
}

// The head's top: the head joint's End Site when it has one, else the head joint itself
// (falling back to the nose joint when only that is mapped).
Eigen::Vector3d head_top(const BvhWorldPositions& world, const ResolvedMap& map) {
  const int head = map.joint[ted10::kHead] >= 0 ? map.joint[ted10::kHead] : map.joint[ted10::kNose];
  if (head < 0) return world.joints[map.joint[ted10::kNeck]];
  if (world.end_sites[head]) return *world.end_sites[head];
  return world.joints[head];
}

}  // namespace

BvhImport import_bvh(const BvhMotion& motion, const BvhImportOptions& options, const std::string& source) {
  if (!(options.fps > 0)) throw InputError(source, "fps", "must be positive");
  if (motion.frame_count() == 0) throw InputError(source, "MOTION", "has no frames");
  BvhImport result;
  result.bone_map = options.bone_map ? *options.bone_map : detect_bone_map(motion.joint_names(), source);
  const ResolvedMap map = resolve(motion, result.bone_map, source);
  const bool head_mapped = map.joint[ted10::kNose] >= 0 && map.joint[ted10::kHead] >= 0;

  const double duration_s = (motion.frame_count() - 1) * motion.frame_time_s;
  // A tiny file with a huge Frame Time would otherwise resample to billions of frames.
  if (!(duration_s <= limits::kMaxMotionSeconds) || !(duration_s * options.fps < 1e9))
    throw InputError(source, "Frame Time",
                     "makes the motion " + std::to_string(duration_s) + " s long, more than the " +
                         std::to_string(int(limits::kMaxMotionSeconds / 3600)) + " hours gesturegen imports at once");
  const int out_frames = static_cast<int>(std::floor(duration_s * options.fps + 1e-3)) + 1;
  PosedJoints posed;
  posed.head_mapped = head_mapped;
  posed.joints.resize(size_t(out_frames));
  posed.head_tops.resize(size_t(out_frames));
  for (int k = 0; k < out_frames; ++k) {
    const BvhWorldPositions world = forward_kinematics(motion, sample_local_poses(motion, k / options.fps));
    for (int j = 0; j < ted10::kJointCount; ++j)
      posed.joints[size_t(k)][j] = map.joint[j] >= 0 ? world.joints[map.joint[j]] : Eigen::Vector3d::Zero();
    posed.head_tops[size_t(k)] = head_top(world, map);
  }
  PosedMotion posed_motion = posed_joints_to_dir_vecs(posed, source);
  result.body_frame = posed_motion.body_frame;

  Clip& clip = result.clip;
  clip.fps = options.fps;
  clip.frame = CoordinateFrame::Dataset;
  clip.dir_vecs = std::move(posed_motion.dir_vecs);

  nlohmann::json joints_used = nlohmann::json::object();
  for (int j = 0; j < ted10::kJointCount; ++j)
    joints_used[std::string(ted10::joint_names()[j])] =
        result.bone_map.joints[j] ? nlohmann::json(*result.bone_map.joints[j]) : nlohmann::json(nullptr);
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  clip.provenance = {{"source", "bvh"},
                     {"file", source},
                     {"bvh_frames", motion.frame_count()},
                     {"bvh_frame_time_s", motion.frame_time_s},
                     {"bone_map", joints_used},
                     {"head", head_mapped ? "mapped" : "from the head's up direction"},
                     {"up_in_file", vec(result.body_frame.up_in_file)},
                     {"facing_in_file", vec(result.body_frame.facing_in_file)}};
  return result;
}

BvhImport import_bvh_file(const std::filesystem::path& path, const BvhImportOptions& options) {
  return import_bvh(read_bvh(path), options, path.string());
}

}  // namespace gesturegen
