#include "core/data/segment_filters.h"

#include <cmath>

#include "core/data/dataset.h"
#include "core/skeleton/direction_vectors.h"

namespace gesturegen {

int segment_count(int frames) { return frames < kSegmentFrames ? 0 : (frames - kSegmentFrames) / kSegmentStride + 1; }

const char* segment_verdict_name(SegmentVerdict verdict) {
  switch (verdict) {
    case SegmentVerdict::Kept: return "kept";
    case SegmentVerdict::TooFewWords: return "too_few_words";
    case SegmentVerdict::Static: return "static";
    case SegmentVerdict::SpineTilted: return "spine_tilted";
    case SegmentVerdict::WristsFrozen: return "wrists_frozen";
  }
  return "?";
}

SegmentVerdict judge_segment(const PoseSequence& clip_poses, int first_frame, const Transcript& words, double fps,
                             const SegmentFilterThresholds& thresholds) {
  const auto segment = clip_poses.middleRows(first_frame, kSegmentFrames);

  const double begin_s = first_frame / fps, end_s = (first_frame + kSegmentFrames) / fps;
  int word_count = 0;
  for (const TimedWord& w : words)
    if (w.end_s > begin_s && w.start_s < end_s) ++word_count;
  if (word_count < thresholds.min_words) return SegmentVerdict::TooFewWords;

  const Eigen::Matrix<float, 1, ted10::kPoseDims> mean = segment.colwise().mean();
  const double motion = (segment.rowwise() - mean).cwiseAbs().mean();
  if (motion < thresholds.min_motion) return SegmentVerdict::Static;

  double worst = 0, sum = 0;
  const Eigen::Vector3f up(0, -1, 0);
  for (int f = 0; f < kSegmentFrames; ++f) {
    const Eigen::Vector3f spine = bone_vector(clip_poses, first_frame + f, 0).normalized();
    const double degrees = std::acos(std::clamp(static_cast<double>(spine.dot(up)), -1.0, 1.0)) * 180.0 / M_PI;
    worst = std::max(worst, degrees);
    sum += degrees;
  }
  if (worst > thresholds.max_spine_degrees || sum / kSegmentFrames > thresholds.mean_spine_degrees)
    return SegmentVerdict::SpineTilted;

  double variance[2];
  for (int side = 0; side < 2; ++side) {
    const int wrist = side == 0 ? ted10::kLeftWrist : ted10::kRightWrist;
    Eigen::Matrix<double, kSegmentFrames, 3> positions;
    for (int f = 0; f < kSegmentFrames; ++f) positions.row(f) = joint_positions(clip_poses, first_frame + f)[wrist].cast<double>();
    const Eigen::RowVector3d centre = positions.colwise().mean();
    variance[side] = (positions.rowwise() - centre).array().square().colwise().sum().sum() / kSegmentFrames;
  }
  if (variance[0] < thresholds.min_wrist_variance && variance[1] < thresholds.min_wrist_variance)
    return SegmentVerdict::WristsFrozen;
  return SegmentVerdict::Kept;
}

}  // namespace gesturegen
