#include "core/gesture_memory/gesture_track.h"

#include <algorithm>

namespace gesturegen {

GestureTrack place_gestures(const std::vector<PlacedGesture>& placed, int first_frame, int frames, float strength) {
  GestureTrack track;
  track.motion = PoseSequence::Zero(frames, ted10::kPoseDims);
  track.confidence.assign(size_t(frames), 0.f);
  std::vector<float> total(size_t(frames), 0.f);
  for (const PlacedGesture& gesture : placed) {
    const int window_start = gesture.onset - kGestureLeadFrames - first_frame;  // in track frames
    for (int k = 0; k < kGestureWindowFrames; ++k) {
      const int t = window_start + k;
      if (t < 0 || t >= frames) continue;
      const float c = gesture.weight * window_taper(k);
      if (c <= 0) continue;
      track.motion.row(t) += c * Eigen::Map<const PoseFrame>(gesture.motion + k * ted10::kPoseDims);
      total[size_t(t)] += c;
      track.confidence[size_t(t)] = std::max(track.confidence[size_t(t)], c);
    }
  }
  const auto& mean = ted10::mean_dir_vec();
  for (int t = 0; t < frames; ++t) {
    if (total[size_t(t)] <= 0) continue;
    track.motion.row(t) /= total[size_t(t)];
    for (int b = 0; b < ted10::kBoneCount; ++b) track.motion.row(t).segment<3>(3 * b) -= mean[size_t(b)].transpose();
    track.confidence[size_t(t)] *= strength;
  }
  return track;
}

void write_generator_track(const GestureTrack& track, float* out) {
  for (Eigen::Index t = 0; t < track.motion.rows(); ++t) {
    const float c = track.confidence[size_t(t)];
    float* row = out + t * kGestureTrackDims;
    for (int d = 0; d < ted10::kPoseDims; ++d) row[d] = track.motion(t, d) * c;
    row[ted10::kPoseDims] = c;
  }
}

}  // namespace gesturegen
