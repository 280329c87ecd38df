// The image layer: anti-aliased shapes cover what they should, the font draws its glyphs, and the
// PNG and EXR writers round-trip through independent readers.
#include <cmath>
#include <numeric>

#include <ImfRgbaFile.h>
#include <gtest/gtest.h>

#include "core/common/atomic_file.h"
#include "core/image/bitmap_font.h"
#include "core/image/exr_writer.h"
#include "core/image/png_writer.h"
#include "core/image/shapes.h"
#include "png_test_decoder.h"
#include "test_support/test_paths.h"

namespace gesturegen::image {
namespace {

float total_coverage(const CoverageMask& mask) {
  return std::accumulate(mask.coverage.begin(), mask.coverage.end(), 0.0f);
}

TEST(Shapes, ThickSegmentCoversTheAreaOfItsCapsuleAtAnySlope) {
  const float width = 5.0f, length = 40.0f;
  const float expected = length * width + static_cast<float>(M_PI) * 0.25f * width * width;
  for (double angle_deg : {0.0, 17.0, 45.0, 90.0, 133.0}) {
    CoverageMask mask(100, 100);
    const float a = static_cast<float>(angle_deg * M_PI / 180.0);
    const Point from{50 - 0.5f * length * std::cos(a), 50 - 0.5f * length * std::sin(a)};
    const Point to{50 + 0.5f * length * std::cos(a), 50 + 0.5f * length * std::sin(a)};
    stroke_segment(mask, from, to, width);
    EXPECT_NEAR(total_coverage(mask), expected, 0.02 * expected) << angle_deg << "°";
  }
}

TEST(Shapes, SegmentEdgesAreAntiAliasedAndTheOutsideIsUntouched) {
  CoverageMask mask(40, 20);
  stroke_segment(mask, {5, 10}, {35, 10}, 3.0f);  // covers y ∈ [8.5, 11.5]
  auto at = [&](int x, int y) { return mask.coverage[y * mask.width + x]; };
  EXPECT_FLOAT_EQ(at(20, 9), 1.0f);   // centre 9.5: 0.5 from the axis
  EXPECT_FLOAT_EQ(at(20, 10), 1.0f);
  EXPECT_NEAR(at(20, 11), 0.5f, 1e-5f);  // centre 11.5 sits on the edge: half covered
  EXPECT_NEAR(at(20, 8), 0.5f, 1e-5f);
  EXPECT_FLOAT_EQ(at(20, 13), 0.0f);
  EXPECT_FLOAT_EQ(at(20, 2), 0.0f);
}

TEST(Shapes, FractionalRectangleCoverageIsItsArea) {
  CoverageMask mask(10, 10);
  fill_rect(mask, 2.25f, 3.5f, 6.75f, 5.0f);
  EXPECT_NEAR(total_coverage(mask), 4.5f * 1.5f, 1e-4f);
  EXPECT_NEAR(mask.coverage[3 * 10 + 2], 0.75f * 0.5f, 1e-6f);
}

TEST(Shapes, CompositingMaxMergedStrokesGivesUniformTranslucency) {
  // Two crossing strokes in one mask, composited at alpha 0.5: the crossing is no darker.
  RgbaImage picture(30, 30);
  CoverageMask mask(30, 30);
  stroke_segment(mask, {2, 15}, {28, 15}, 4);
  stroke_segment(mask, {15, 2}, {15, 28}, 4);
  composite(picture, mask, {1, 0, 0, 0.5f});
  EXPECT_NEAR(picture.at(15, 15)[3], 0.5f, 1e-6f);
  EXPECT_NEAR(picture.at(5, 15)[3], 0.5f, 1e-6f);
  EXPECT_NEAR(picture.at(5, 15)[0], 0.5f, 1e-6f);  // premultiplied red
  EXPECT_FLOAT_EQ(picture.at(5, 5)[3], 0.0f);
}

TEST(Srgb, TransferFunctionRoundTripsAndHitsKnownValues) {
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.21404f, 1e-4f);
  for (float v = 0; v <= 1.0f; v += 0.05f) EXPECT_NEAR(linear_to_srgb(srgb_to_linear(v)), v, 1e-5f);
}

TEST(BitmapFont, GlyphsHaveTheirShapesAndLowerCaseIsUpperCase) {
  // '1': the stem in the middle column from top to bottom, a foot three wide.
  for (int row = 0; row < kGlyphHeight; ++row) EXPECT_TRUE(glyph_pixel('1', 2, row)) << row;
  EXPECT_TRUE(glyph_pixel('1', 1, 6));
  EXPECT_FALSE(glyph_pixel('1', 0, 3));
  EXPECT_TRUE(glyph_pixel('-', 0, 3));
  EXPECT_FALSE(glyph_pixel('-', 0, 2));
  for (int row = 0; row < kGlyphHeight; ++row)
    for (int column = 0; column < kGlyphWidth; ++column)
      EXPECT_EQ(glyph_pixel('a', column, row), glyph_pixel('A', column, row));
  EXPECT_EQ(text_width("12", 2), 2 * (2 * 6 - 1));
}

TEST(BitmapFont, DrawnTextCoversExactlyTheGlyphPixels) {
  CoverageMask mask(40, 20);
  draw_text(mask, "7", 3, 2, 2);
  int set_font_pixels = 0;
  for (int row = 0; row < kGlyphHeight; ++row)
    for (int column = 0; column < kGlyphWidth; ++column) {
      const bool set = glyph_pixel('7', column, row);
      set_font_pixels += set;
      EXPECT_FLOAT_EQ(mask.coverage[(2 + row * 2 + 1) * 40 + 3 + column * 2 + 1], set ? 1.0f : 0.0f);
    }
  EXPECT_NEAR(total_coverage(mask), 4.0f * set_font_pixels, 1e-4f);
}

RgbaImage test_picture() {
  RgbaImage picture(23, 11);  // odd sizes catch stride mistakes
  for (int y = 0; y < picture.height; ++y)
    for (int x = 0; x < picture.width; ++x) {
      float* p = picture.at(x, y);
      const float alpha = (x + y) % 3 == 0 ? 0.0f : (x % 2 ? 1.0f : 0.5f);
      p[0] = alpha * x / 22.0f;
      p[1] = alpha * y / 10.0f;
      p[2] = alpha * 0.25f;
      p[3] = alpha;
    }
  return picture;
}

TEST(PngWriter, DecodesToTheSameSrgbPixels) {
  const RgbaImage picture = test_picture();
  const auto path = test::scratch_dir("png_writer") / "picture.png";
  write_png(path, picture);
  const test::DecodedPng png = test::decode_png(read_whole_file(path));
  EXPECT_EQ(png.width, 23);
  EXPECT_EQ(png.height, 11);
  ASSERT_EQ(png.channels, 4);
  EXPECT_EQ(png.pixels, to_srgb8_rgba(picture));
  // And the values are what sRGB encoding says: pixel (1, 1): alpha 1, r = 1/22 linear.
  const std::uint8_t* p = png.pixels.data() + 4 * (1 * 23 + 1);
  EXPECT_EQ(p[3], 255);
  EXPECT_EQ(p[0], static_cast<int>(std::lround(255 * linear_to_srgb(1 / 22.0f))));
}

TEST(ExrWriter, ReadsBackLinearPremultipliedWithAlpha) {
  const RgbaImage picture = test_picture();
  const auto path = test::scratch_dir("exr_writer") / "picture.exr";
  write_exr(path, picture);
  Imf::RgbaInputFile file(path.c_str());
  ASSERT_TRUE(file.channels() & Imf::WRITE_A);
  const Imath::Box2i window = file.dataWindow();
  const int width = window.max.x - window.min.x + 1, height = window.max.y - window.min.y + 1;
  ASSERT_EQ(width, 23);
  ASSERT_EQ(height, 11);
  std::vector<Imf::Rgba> pixels(width * height);
  file.setFrameBuffer(pixels.data() - window.min.x - window.min.y * width, 1, width);
  file.readPixels(window.min.y, window.max.y);
  for (int i = 0; i < width * height; ++i) {
    EXPECT_NEAR(float(pixels[i].r), picture.pixels[4 * i + 0], 1e-3f);
    EXPECT_NEAR(float(pixels[i].g), picture.pixels[4 * i + 1], 1e-3f);
    EXPECT_NEAR(float(pixels[i].a), picture.pixels[4 * i + 3], 1e-3f);
  }
}

}  // namespace
}  // namespace gesturegen::image
