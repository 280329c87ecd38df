#include "core/metrics/motion_samples.h"

#include <fmt/core.h>

#include "core/common/input_error.h"
#include "core/metrics/diversity_metrics.h"
#include "core/metrics/vector_angle.h"

namespace gesturegen {

namespace {

Eigen::Vector3d bone_of(const PoseSequence& poses, Eigen::Index frame, int bone) {
  return bone_vector(poses, frame, bone).cast<double>();
}

// How far one bone turned from frame t − 1 to frame t, in degrees. Clip vectors are unit (the
// clip reader checks), so no zero vector reaches here; 0° would be "did not turn".
double turn_deg(const PoseSequence& poses, Eigen::Index t, int bone) {
  return angle_between_deg(bone_of(poses, t, bone), bone_of(poses, t - 1, bone), 0.0);
}

}  // namespace

void MotionSamples::add(const FramedPoses& clip, const std::string& source) {
  const PoseSequence& poses = clip.dir_vecs;
  const Eigen::Index frames = poses.rows();
  if (frames < 3)
    throw InputError(source, "dir_vecs", fmt::format("has {} frames; the motion figures need at least 3", frames));
  if (clip.fps != kMotionFps)
    throw InputError(source, "fps",
                     fmt::format("is {}; the motion figures are defined at {} fps (import-bvh resamples a BVH)",
                                 clip.fps, kMotionFps));

  for (Eigen::Index t = 1; t < frames; ++t) {
    left_speed_.push_back((turn_deg(poses, t, ted10::kLeftUpperArm) + turn_deg(poses, t, ted10::kLeftForearm)) / 2.0 *
                          clip.fps);
    right_speed_.push_back(
        (turn_deg(poses, t, ted10::kRightUpperArm) + turn_deg(poses, t, ted10::kRightForearm)) / 2.0 * clip.fps);
  }
  const Eigen::Vector3d down = -up_direction(clip.frame).cast<double>();
  for (Eigen::Index t = 0; t < frames; ++t) {
    left_raise_.push_back(angle_between_deg(bone_of(poses, t, ted10::kLeftUpperArm), down, 0.0));
    right_raise_.push_back(angle_between_deg(bone_of(poses, t, ted10::kRightUpperArm), down, 0.0));
  }
  const PoseSequence in_dataset_frame = convert_frame(poses, clip.frame, CoordinateFrame::Dataset);
  pose_features_.insert(pose_features_.end(), in_dataset_frame.data(), in_dataset_frame.data() + in_dataset_frame.size());

  // e_absdiv's angles are between velocities, which a rotation of the frame does not change.
  const double weight = static_cast<double>(frames - 2);
  reversal_sum_ += absolute_diversity(poses, kJitterThresholdDeg) * weight;
  reversal_weight_ += weight;
  ++clips_;
}

std::vector<double> MotionSamples::arm_speed_deg_s() const {
  std::vector<double> both(left_speed_.size());
  for (std::size_t i = 0; i < both.size(); ++i) both[i] = (left_speed_[i] + right_speed_[i]) / 2.0;
  return both;
}

std::vector<double> MotionSamples::upper_arm_raise_deg() const {
  std::vector<double> both = left_raise_;
  both.insert(both.end(), right_raise_.begin(), right_raise_.end());
  return both;
}

Eigen::MatrixXd MotionSamples::pose_features() const {
  const Eigen::Index rows = static_cast<Eigen::Index>(pose_features_.size() / ted10::kPoseDims);
  return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, ted10::kPoseDims, Eigen::RowMajor>>(
             pose_features_.data(), rows, ted10::kPoseDims)
      .cast<double>();
}

double MotionSamples::jitter() const {
  return reversal_weight_ > 0 ? reversal_sum_ / reversal_weight_ : 0.0;
}

}  // namespace gesturegen
