#include "core/data/posed_joints.h"

#include <cmath>

#include "core/common/input_error.h"
#include "core/skeleton/direction_vectors.h"

namespace gesturegen {

namespace {

constexpr double kAxisSnapDegrees = 35.0;

using FilePositions = std::array<Eigen::Vector3d, ted10::kJointCount>;  // the skeleton's axes and unit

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

PosedMotion posed_joints_to_dir_vecs(const PosedJoints& posed, const std::string& source) {
  if (posed.joints.empty()) throw InputError(source, "", "has no frames");
  PosedMotion out;
  out.body_frame = estimate_body_frame(posed.joints, source);
  const Eigen::Matrix3d& rotation = out.body_frame.file_to_dataset;
  const int frames = int(posed.joints.size());
  out.dir_vecs.resize(frames, ted10::kPoseDims);
  for (int k = 0; k < frames; ++k) {
    const FilePositions& positions = posed.joints[size_t(k)];
    JointPositions joints;
    for (int j = 0; j < ted10::kJointCount; ++j) joints[j] = (rotation * positions[j]).cast<float>();
    if (!posed.head_mapped) {
      const Eigen::Vector3f head_up = (rotation * (posed.head_tops[size_t(k)] - positions[ted10::kNeck])).cast<float>();
      if (head_up.norm() < 1e-9f)
        throw InputError(source, "head", "sits on the neck at frame " + std::to_string(k) + ": no head direction");
      place_head(joints, head_up);
    }
    out.dir_vecs.row(k) = direction_vectors(joints, source.c_str());
  }
  return out;
}

}  // namespace gesturegen
