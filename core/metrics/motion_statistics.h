#pragma once
// How human a motion looks, as a handful of figures over whole clips (issue 30; how to read them:
// docs/evaluation.md). From the per-frame series of motion_samples.h:
//   arm_speed_deg_s         mean over steps of the four arm bones' turn per frame × fps (°/s);
//   left/right_arm_speed    the same for each arm's upper arm and forearm alone;
//   speed_balance           left / right arm speed (1 = both arms equally busy; null when the
//                           right arm never moves);
//   raise_mean/sd_deg       the upper arms' angle to straight down, mean and standard deviation
//                           (population: divided by n) over frames and both arms;
//   raised_above_60_share   share of frames where either upper arm is raised more than 60°;
//   near_rest_share         share of frames where both upper arms are within 15° of straight down;
//   jitter_e_absdiv_90      e_absdiv at 90°: share of velocity-direction reversals sharper than
//                           90° (diversity_metrics.h), pooled over the clips.
// A real speaker of conversational English (issue 30) has 69 °/s, raise 27.3° ± 12.7°, 4.1 % of
// frames above 60° and e_absdiv 0.083.
#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/metrics/motion_samples.h"

namespace gesturegen {

constexpr double kRaisedAboveDeg = 60.0;  // "a raised arm": more than this from straight down
constexpr double kNearRestDeg = 15.0;     // "at rest": both upper arms at most this from down

struct MotionStatistics {
  int clips = 0;
  int64_t frames = 0;
  double arm_speed_deg_s = 0, left_arm_speed_deg_s = 0, right_arm_speed_deg_s = 0;
  std::optional<double> speed_balance;
  double raise_mean_deg = 0, raise_sd_deg = 0;
  double raised_above_60_share = 0, near_rest_share = 0;
  double jitter_e_absdiv_90 = 0;
};

// Throws InputError when no clip was added.
MotionStatistics motion_statistics(const MotionSamples& samples);

// {"clips", "frames", "arm_speed_deg_s", "left_arm_speed_deg_s", "right_arm_speed_deg_s",
//  "speed_balance" (number | null), "raise_mean_deg", "raise_sd_deg", "raised_above_60_share",
//  "near_rest_share", "jitter_e_absdiv_90"}; shares are fractions in [0, 1].
nlohmann::json to_json(const MotionStatistics& statistics);

}  // namespace gesturegen
