#include "core/gesture_memory/gesture_window.h"

#include <algorithm>
#include <vector>

#include "core/metrics/vector_angle.h"

namespace gesturegen {

float window_taper(int offset) {
  if (offset < 0 || offset >= kGestureWindowFrames) return 0.f;
  const int from_edge = std::min(offset, kGestureWindowFrames - 1 - offset);
  if (from_edge >= kGestureTaperFrames) return 1.f;
  return float(from_edge + 1) / float(kGestureTaperFrames + 1);
}

PoseFrame clip_rest_pose(const PoseSequence& clip) {
  PoseFrame rest = PoseFrame::Zero();
  if (clip.rows() == 0) return rest;
  std::vector<float> column(size_t(clip.rows()));
  for (int d = 0; d < ted10::kPoseDims; ++d) {
    for (Eigen::Index f = 0; f < clip.rows(); ++f) column[size_t(f)] = clip(f, d);
    const auto middle = column.begin() + column.size() / 2;
    std::nth_element(column.begin(), middle, column.end());
    rest(d) = *middle;
  }
  return rest;
}

double window_departure_deg(const float* window, const PoseFrame& rest) {
  double sum = 0;
  for (int f = 0; f < kGestureWindowFrames; ++f)
    for (int b = 0; b < ted10::kBoneCount; ++b) {
      const float* v = window + f * ted10::kPoseDims + 3 * b;
      sum += angle_between_deg(Eigen::Vector3d(v[0], v[1], v[2]),
                               Eigen::Vector3d(rest(3 * b), rest(3 * b + 1), rest(3 * b + 2)), 0.0);
    }
  return sum / (kGestureWindowFrames * ted10::kBoneCount);
}

double window_distance_deg(const float* a, const float* b) {
  double sum = 0;
  for (int i = 0; i < kGestureWindowFrames * ted10::kBoneCount; ++i) {
    const float *u = a + 3 * i, *v = b + 3 * i;
    sum += angle_between_deg(Eigen::Vector3d(u[0], u[1], u[2]), Eigen::Vector3d(v[0], v[1], v[2]), 0.0);
  }
  return sum / (kGestureWindowFrames * ted10::kBoneCount);
}

float gesture_weight(double departure_deg, double distance_deg) {
  const double departure = std::clamp(departure_deg / kFullWeightDepartureDeg, 0.0, 1.0);
  const double consistency = std::clamp(1.0 - distance_deg / kConsistentWithinDeg, 0.0, 1.0);
  return float(departure * consistency);
}

}  // namespace gesturegen
