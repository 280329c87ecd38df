#pragma once
// Cutting clips into training segments and the TED Gesture dataset's segment filters
// (Yoon et al. 2020, DESIGN §4). Poses are ted10 dir-vecs in the dataset frame (up −y);
// segment starts and lengths are frames at 15 fps.
#include <string>

#include "core/skeleton/pose_sequence.h"
#include "core/text/timed_word.h"

namespace gesturegen {

constexpr int kSegmentStride = 10;

// Segments of kSegmentFrames at stride kSegmentStride that fit in `frames`: ⌊(n − 34)/10⌋ + 1,
// or 0 when n < 34. Segment i starts at frame 10·i.
int segment_count(int frames);

struct SegmentFilterThresholds {
  int min_words = 2;                 // words overlapping the segment's time span
  double min_motion = 0.02;          // mean over frames and the 27 values of |pose − mean pose|
  double max_spine_degrees = 30.0;   // spine→neck from vertical, worst frame
  double mean_spine_degrees = 20.0;  // … averaged over the frames
  double min_wrist_variance = 0.0014; // variance of a wrist's position (mean bone lengths, spine
                                      // at the origin), summed over x, y, z; dropped only when
                                      // BOTH wrists are below it
};

// Why a segment is dropped; the first failing filter in this order counts.
enum class SegmentVerdict { Kept, TooFewWords, Static, SpineTilted, WristsFrozen };
const char* segment_verdict_name(SegmentVerdict verdict);  // "kept", "too_few_words", "static", …

SegmentVerdict judge_segment(const PoseSequence& clip_poses, int first_frame, const Transcript& words,
                             double fps = 15.0, const SegmentFilterThresholds& thresholds = {});

}  // namespace gesturegen
