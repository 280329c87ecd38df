#include "core/metrics/motion_statistics.h"

#include <cmath>
#include <numeric>

#include "core/common/input_error.h"

namespace gesturegen {

namespace {

double mean_of(const std::vector<double>& values) {
  return values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
}

double population_sd(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  const double mean = mean_of(values);
  double squares = 0;
  for (double v : values) squares += (v - mean) * (v - mean);
  return std::sqrt(squares / double(values.size()));
}

}  // namespace

MotionStatistics motion_statistics(const MotionSamples& samples) {
  if (samples.clips() == 0) throw InputError("motion", "clips", "no clip was given");
  MotionStatistics s;
  s.clips = samples.clips();
  s.frames = samples.frames();
  s.left_arm_speed_deg_s = mean_of(samples.left_speed_deg_s());
  s.right_arm_speed_deg_s = mean_of(samples.right_speed_deg_s());
  s.arm_speed_deg_s = mean_of(samples.arm_speed_deg_s());
  if (s.right_arm_speed_deg_s > 0) s.speed_balance = s.left_arm_speed_deg_s / s.right_arm_speed_deg_s;
  const std::vector<double> raises = samples.upper_arm_raise_deg();
  s.raise_mean_deg = mean_of(raises);
  s.raise_sd_deg = population_sd(raises);
  const std::vector<double>& left = samples.left_raise_deg();
  const std::vector<double>& right = samples.right_raise_deg();
  int64_t raised = 0, resting = 0;
  for (std::size_t t = 0; t < left.size(); ++t) {
    if (left[t] > kRaisedAboveDeg || right[t] > kRaisedAboveDeg) ++raised;
    if (left[t] <= kNearRestDeg && right[t] <= kNearRestDeg) ++resting;
  }
  s.raised_above_60_share = double(raised) / double(s.frames);
  s.near_rest_share = double(resting) / double(s.frames);
  s.jitter_e_absdiv_90 = samples.jitter();
  return s;
}

nlohmann::json to_json(const MotionStatistics& s) {
  return {{"clips", s.clips},
          {"frames", s.frames},
          {"arm_speed_deg_s", s.arm_speed_deg_s},
          {"left_arm_speed_deg_s", s.left_arm_speed_deg_s},
          {"right_arm_speed_deg_s", s.right_arm_speed_deg_s},
          {"speed_balance", s.speed_balance ? nlohmann::json(*s.speed_balance) : nlohmann::json(nullptr)},
          {"raise_mean_deg", s.raise_mean_deg},
          {"raise_sd_deg", s.raise_sd_deg},
          {"raised_above_60_share", s.raised_above_60_share},
          {"near_rest_share", s.near_rest_share},
          {"jitter_e_absdiv_90", s.jitter_e_absdiv_90}};
}

}  // namespace gesturegen
