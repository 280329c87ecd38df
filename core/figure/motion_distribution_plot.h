#pragma once
// The distributions behind the motion statistics (core/metrics/motion_statistics.h), drawn side
// by side for a generated motion and its reference — what `gesturegen motion --plot` writes:
//   left panel   histogram of the per-step arm speed (°/s, the mean turn of the four arm bones);
//   right panel  histogram of the upper-arm raise (° from straight down, both arms, every frame),
//                with the 60° line that "raised" counts beyond.
// Each bin holds one bar per motion, side by side, its height the share of that motion's samples
// in the bin (so motions of different lengths compare); the last bin also takes every larger
// value. A thin vertical line in each motion's colour marks its mean. Bin ranges fit both
// motions: arm speed up to its 98th percentile rounded up to 50 °/s (ticks every 50; beyond
// 300 °/s, to 100 with ticks every 100), raise up to the largest raise rounded up to 30° (at
// least 90°; ticks every 30°). Drawn with the built-in font and shapes, on white.
#include <string>
#include <vector>

#include "core/image/rgba_image.h"
#include "core/metrics/motion_samples.h"

namespace gesturegen::figure {

struct LabelledMotion {
  std::string label;  // drawn in the legend (the 5×7 font: upper case, digits, some marks)
  const MotionSamples* samples = nullptr;
};

// One or more motions (blue, orange, green, … in order). Opaque image.
image::RgbaImage draw_motion_distributions(const std::vector<LabelledMotion>& motions);

}  // namespace gesturegen::figure
