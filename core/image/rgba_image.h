#pragma once
// A float RGBA image in linear light with premultiplied alpha (the OpenEXR convention), and the
// coverage masks shapes are drawn into before they are composited onto it.
// Pixel coordinates: x to the right, y downwards, row 0 at the top; pixel (x, y) covers the
// square [x, x+1) × [y, y+1), so its centre is (x + 0.5, y + 0.5).
#include <cstdint>
#include <vector>

namespace gesturegen::image {

// A colour with straight (not premultiplied) alpha, in linear light.
struct LinearColor {
  float r = 0, g = 0, b = 0, a = 1;
};

// An sRGB-encoded 8-bit colour (what designers write as #rrggbb) converted to linear light.
LinearColor srgb8(std::uint8_t r, std::uint8_t g, std::uint8_t b, float alpha = 1.0f);

// sRGB transfer function and its inverse, on [0, 1].
float srgb_to_linear(float encoded);
float linear_to_srgb(float linear);

struct RgbaImage {
  int width = 0, height = 0;
  std::vector<float> pixels;  // width × height × (r, g, b, a), premultiplied, row-major

  RgbaImage() = default;
  RgbaImage(int width_px, int height_px);  // fully transparent

  float* at(int x, int y) { return pixels.data() + 4 * (static_cast<std::size_t>(y) * width + x); }
  const float* at(int x, int y) const {
    return pixels.data() + 4 * (static_cast<std::size_t>(y) * width + x);
  }
};

// How much of each pixel a shape covers, in [0, 1]. Shapes drawn into one mask merge by taking the
// maximum, so overlapping strokes of one translucent figure do not darken where they meet.
struct CoverageMask {
  int width = 0, height = 0;
  std::vector<float> coverage;

  CoverageMask(int width_px, int height_px);
  void cover(int x, int y, float amount);  // max-merges; ignores pixels outside
  void clear();
};

// Composites colour × coverage over the image ("over" operator, premultiplied).
void composite(RgbaImage& image, const CoverageMask& mask, const LinearColor& color);

// Composites the image over an opaque background colour: the result has alpha 1 everywhere.
RgbaImage flattened(const RgbaImage& image, const LinearColor& background);

// 8-bit sRGB with straight alpha, width × height × 4, for PNG.
std::vector<std::uint8_t> to_srgb8_rgba(const RgbaImage& image);

}  // namespace gesturegen::image
