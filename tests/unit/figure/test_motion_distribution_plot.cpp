// The distribution plot: one colour per motion (and only the motions given), a fixed size
// whatever the clips' lengths, opaque.
#include <cmath>

#include <gtest/gtest.h>

#include "core/figure/motion_distribution_plot.h"
#include "test_support/wobbling_poses.h"

namespace gesturegen::figure {
namespace {

MotionSamples wobbling(int frames, double amplitude) {
  const PoseSequence poses = test::wobbling_poses(frames, 0.0, amplitude);
  MotionSamples samples;
  samples.add({poses, CoordinateFrame::Dataset, 15.0}, "test clip");
  return samples;
}

// How many pixels have exactly this sRGB colour (the flattened image: bars are fully covered
// inside, so their pixels are the colour itself).
int pixels_of(const image::RgbaImage& picture, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const std::vector<std::uint8_t> bytes = image::to_srgb8_rgba(picture);
  int count = 0;
  for (std::size_t i = 0; i < bytes.size(); i += 4)
    if (bytes[i] == r && bytes[i + 1] == g && bytes[i + 2] == b) ++count;
  return count;
}

TEST(MotionDistributionPlot, EachMotionHasItsColourAndOnlyThoseGivenAreDrawn) {
  const MotionSamples calm = wobbling(40, 0.1), lively = wobbling(300, 0.5);
  const image::RgbaImage alone = draw_motion_distributions({{"calm", &calm}});
  const image::RgbaImage both = draw_motion_distributions({{"calm", &calm}, {"lively", &lively}});
  EXPECT_GT(pixels_of(alone, 0x48, 0x78, 0xcf), 200);
  EXPECT_EQ(pixels_of(alone, 0xe5, 0x98, 0x4a), 0);
  EXPECT_GT(pixels_of(both, 0xe5, 0x98, 0x4a), 200);
  EXPECT_EQ(alone.width, both.width);
  EXPECT_EQ(alone.height, both.height);
  for (std::size_t i = 3; i < both.pixels.size(); i += 4) ASSERT_FLOAT_EQ(both.pixels[i], 1.0f);
}

}  // namespace
}  // namespace gesturegen::figure
