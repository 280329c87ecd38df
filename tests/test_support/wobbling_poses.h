#pragma once
// A ted10 sequence in the dataset frame that moves every bone, each a little differently, and
// reverses now and then: near the mean pose, unit vectors. `phase` makes another such motion.
#include <cmath>

#include "core/skeleton/pose_sequence.h"

namespace gesturegen::test {

inline PoseSequence wobbling_poses(int frames, double phase, double amplitude = 0.3) {
  PoseSequence poses(frames, ted10::kPoseDims);
  for (int t = 0; t < frames; ++t)
    for (int b = 0; b < ted10::kBoneCount; ++b) {
      const Eigen::Vector3f wobble(float(amplitude * std::sin(0.7 * t + b + phase)),
                                   float(0.7 * amplitude * std::cos(1.3 * t * (b % 3 + 1))),
                                   float(0.8 * amplitude * std::sin(2.9 * t + phase)));
      bone_vector(poses, t, b) = (ted10::mean_dir_vec()[b] + wobble).normalized();
    }
  return poses;
}

}  // namespace gesturegen::test
