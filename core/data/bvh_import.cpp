#include "core/data/bvh_import.h"

#include <cmath>

#include "core/common/input_error.h"
#include "core/common/input_limits.h"
#include "core/skeleton/direction_vectors.h"

namespace gesturegen {

namespace {

constexpr double kAxisSnapDegrees = 35.0;

using FilePositions = std::array<Eigen::Vector3d, ted10::kJointCount>;  // file axes and unit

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

Eigen::Vector3d nearest_axis_if_close(const Eigen::Vector3d& direction) {
  Eigen::Index axis = 0;
  direction.cwiseAbs().maxCoeff(&axis);
  Eigen::Vector3d snapped = Eigen::Vector3d::Zero();
  snapped[axis] = direction[axis] > 0 ? 1.0 : -1.0;
  const double angle = std::acos(std::clamp(snapped.dot(direction), -1.0, 1.0)) * 180.0 / M_PI;
  return angle <= kAxisSnapDegrees ? snapped : direction;
}

BodyFrame estimate_body_frame(const std::vector<FilePositions>& frames, const std::string& source) {
  Eigen::Vector3d up_sum = Eigen::Vector3d::Zero();
  for (const FilePositions& p : frames) {
    const Eigen::Vector3d spine_to_neck = p[ted10::kNeck] - p[ted10::kSpine];
    if (spine_to_neck.norm() > 0) up_sum += spine_to_neck.normalized();
  }
  if (up_sum.norm() < 1e-9) throw InputError(source, "spine, neck", "coincide in every frame: no up direction");
  const Eigen::Vector3d up = nearest_axis_if_close(up_sum.normalized());

  Eigen::Vector3d facing_sum = Eigen::Vector3d::Zero();
  for (const FilePositions& p : frames) {
    const Eigen::Vector3d right_to_left = p[ted10::kLeftShoulder] - p[ted10::kRightShoulder];
    const Eigen::Vector3d facing = right_to_left.cross(up);
    if (facing.norm() > 1e-12) facing_sum += facing.normalized();
  }
  facing_sum -= up * up.dot(facing_sum);
  if (facing_sum.norm() < 1e-9)
    throw InputError(source, "l_shoulder, r_shoulder",
                     "the shoulder line never crosses the up direction: no facing can be told");
  const Eigen::Vector3d facing = facing_sum.normalized();
  const Eigen::Vector3d left = up.cross(facing);  // the character's left

  BodyFrame body;
  body.up_in_file = up;
  body.facing_in_file = facing;
  // Dataset frame: x = the character's right (−left), y = down (−up), z = facing.
  body.file_to_dataset.row(0) = -left.transpose();
  body.file_to_dataset.row(1) = -up.transpose();
  body.file_to_dataset.row(2) = facing.transpose();
  return body;
}

// The two head vectors (neck→nose, nose→head) from the head's up direction, in the ted10 mean
// pose's proportions, the face towards +z (dataset frame).
void place_head(JointPositions& joints, const Eigen::Vector3f& head_up_dataset) {
  const auto& mean = ted10::mean_dir_vec();
  Eigen::Vector3f head_up = head_up_dataset.normalized();
  Eigen::Vector3f forward = Eigen::Vector3f::UnitZ() - head_up * head_up.z();
  if (forward.norm() < 1e-6) forward = Eigen::Vector3f::UnitY().cross(head_up);  // face straight up/down
  forward.normalize();
  // In the mean pose "up" is −y: the up share of a mean vector is −y, the forward share z.
  const Eigen::Vector3f to_nose = (-mean[1].y() * head_up + mean[1].z() * forward).normalized();
  const Eigen::Vector3f to_head = (-mean[2].y() * head_up + mean[2].z() * forward).normalized();
  const auto& bones = ted10::bones();
  joints[ted10::kNose] = joints[ted10::kNeck] + bones[1].mean_length * to_nose;
  joints[ted10::kHead] = joints[ted10::kNose] + bones[2].mean_length * to_head;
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
  std::vector<FilePositions> positions(out_frames);
  std::vector<Eigen::Vector3d> head_tops(out_frames);
  for (int k = 0; k < out_frames; ++k) {
    const BvhWorldPositions world = forward_kinematics(motion, sample_local_poses(motion, k / options.fps));
    for (int j = 0; j < ted10::kJointCount; ++j)
      positions[k][j] = map.joint[j] >= 0 ? world.joints[map.joint[j]] : Eigen::Vector3d::Zero();
    head_tops[k] = head_top(world, map);
  }
  result.body_frame = estimate_body_frame(positions, source);
  const Eigen::Matrix3d& rotation = result.body_frame.file_to_dataset;

  Clip& clip = result.clip;
  clip.fps = options.fps;
  clip.frame = CoordinateFrame::Dataset;
  clip.dir_vecs.resize(out_frames, ted10::kPoseDims);
  for (int k = 0; k < out_frames; ++k) {
    JointPositions joints;
    for (int j = 0; j < ted10::kJointCount; ++j) joints[j] = (rotation * positions[k][j]).cast<float>();
    if (!head_mapped) {
      const Eigen::Vector3f head_up = (rotation * (head_tops[k] - positions[k][ted10::kNeck])).cast<float>();
      if (head_up.norm() < 1e-9f)
        throw InputError(source, "head", "sits on the neck at frame " + std::to_string(k) + ": no head direction");
      place_head(joints, head_up);
    }
    clip.dir_vecs.row(k) = direction_vectors(joints, source.c_str());
  }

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
