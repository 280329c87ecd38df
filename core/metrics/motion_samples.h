#pragma once
// The per-frame series that the motion statistics (motion_statistics.h) and their plots are made
// of, gathered from one clip or pooled over many (issue 30; docs/evaluation.md):
//   arm speed     per step between consecutive frames t−1 → t, the angle each arm bone turned,
//                 × fps, in °/s: left = mean of the left upper arm and forearm, right likewise;
//                 the arm speed of the step is the mean of all four bones, (left + right) / 2;
//   upper-arm raise per frame and arm, the angle between the upper arm and straight down — the
//                 down of the clip's own coordinate frame (coordinate_frame.h), so a dataset-frame
//                 clip and its glTF twin give the same angles;
//   pose features per frame, the 27 direction-vector components in the dataset frame (one frame
//                 for every clip, so the Fréchet distance compares like with like);
//   reversals     e_absdiv at 90° of each clip (diversity_metrics.h), kept with its weight l − 2
//                 so that pooled clips count every velocity-direction change once.
// Steps never cross from one clip into the next: each clip is added on its own.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/skeleton/framed_poses.h"

namespace gesturegen {

// The rate every motion figure is defined at: e_absdiv and per-step speeds depend on it.
constexpr double kMotionFps = 15.0;

class MotionSamples {
 public:
  // Adds one whole clip. `source` names it in errors: throws InputError for fewer than 3 frames
  // (e_absdiv needs them) and for a rate other than kMotionFps.
  void add(const FramedPoses& clip, const std::string& source);

  const std::vector<double>& left_speed_deg_s() const { return left_speed_; }    // one per step
  const std::vector<double>& right_speed_deg_s() const { return right_speed_; }  // one per step
  std::vector<double> arm_speed_deg_s() const;                                    // one per step
  const std::vector<double>& left_raise_deg() const { return left_raise_; }      // one per frame
  const std::vector<double>& right_raise_deg() const { return right_raise_; }    // one per frame
  // Both arms' raises, left then right: two samples per frame.
  std::vector<double> upper_arm_raise_deg() const;
  // frames × 27, dataset frame, in the order the clips were added.
  Eigen::MatrixXd pose_features() const;

  // Reversal share pooled over the clips: Σ e_absdiv·(l − 2) / Σ (l − 2).
  double jitter() const;

  int64_t frames() const { return static_cast<int64_t>(left_raise_.size()); }
  int clips() const { return clips_; }

 private:
  std::vector<double> left_speed_, right_speed_, left_raise_, right_raise_;
  std::vector<float> pose_features_;  // row-major, 27 per frame
  double reversal_sum_ = 0, reversal_weight_ = 0;
  int clips_ = 0;
};

}  // namespace gesturegen
