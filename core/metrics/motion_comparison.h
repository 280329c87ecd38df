#pragma once
// A motion beside a reference (issue 30; docs/evaluation.md): both sides' motion statistics
// (motion_statistics.h), their ratios generated / reference, and the Fréchet distance between the
// two per-frame pose distributions. The clips may differ in length: only distributions are
// compared, never frame against frame.
//   pose_frechet_distance   frechet_distance.h between Gaussian fits of the per-frame pose
//                           features: the 27 direction-vector components of every frame, both
//                           sides in the dataset frame (0 = the same mean pose and spread).
#include <nlohmann/json.hpp>

#include "core/metrics/motion_statistics.h"

namespace gesturegen {

struct MotionComparison {
  MotionStatistics generated, reference;
  double pose_frechet_distance = 0;
};

// Throws InputError when either side has no clip.
MotionComparison compare_motion(const MotionSamples& generated, const MotionSamples& reference);

// {"generated": {…}, "reference": {…}, "pose_frechet_distance": x,
//  "ratios": {figure: generated / reference, or null where the reference's figure is 0 or null}}
// with a ratio for every figure of to_json(MotionStatistics) but the counts (clips, frames).
nlohmann::json to_json(const MotionComparison& comparison);

}  // namespace gesturegen
