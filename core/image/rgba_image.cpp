#include "core/image/rgba_image.h"

#include <algorithm>
#include <cmath>

namespace gesturegen::image {

float srgb_to_linear(float encoded) {
  encoded = std::clamp(encoded, 0.0f, 1.0f);
  return encoded <= 0.04045f ? encoded / 12.92f : std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float linear) {
  linear = std::clamp(linear, 0.0f, 1.0f);
  return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

LinearColor srgb8(std::uint8_t r, std::uint8_t g, std::uint8_t b, float alpha) {
  return {srgb_to_linear(r / 255.0f), srgb_to_linear(g / 255.0f), srgb_to_linear(b / 255.0f), alpha};
}

RgbaImage::RgbaImage(int width_px, int height_px)
    : width(width_px), height(height_px),
      pixels(static_cast<std::size_t>(width_px) * height_px * 4, 0.0f) {}

CoverageMask::CoverageMask(int width_px, int height_px)
    : width(width_px), height(height_px), coverage(static_cast<std::size_t>(width_px) * height_px, 0.0f) {}

void CoverageMask::cover(int x, int y, float amount) {
  if (x < 0 || y < 0 || x >= width || y >= height || amount <= 0) return;
  float& value = coverage[static_cast<std::size_t>(y) * width + x];
  value = std::max(value, std::min(amount, 1.0f));
}

void CoverageMask::clear() { std::fill(coverage.begin(), coverage.end(), 0.0f); }

void composite(RgbaImage& image, const CoverageMask& mask, const LinearColor& color) {
  const int width = std::min(image.width, mask.width);
  const int height = std::min(image.height, mask.height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const float alpha = color.a * mask.coverage[static_cast<std::size_t>(y) * mask.width + x];
      if (alpha <= 0) continue;
      float* pixel = image.at(x, y);
      const float keep = 1.0f - alpha;
      pixel[0] = color.r * alpha + pixel[0] * keep;
      pixel[1] = color.g * alpha + pixel[1] * keep;
      pixel[2] = color.b * alpha + pixel[2] * keep;
      pixel[3] = alpha + pixel[3] * keep;
    }
  }
}

RgbaImage flattened(const RgbaImage& image, const LinearColor& background) {
  RgbaImage out = image;
  for (std::size_t i = 0; i < out.pixels.size(); i += 4) {
    const float keep = 1.0f - out.pixels[i + 3];
    out.pixels[i + 0] += background.r * keep;
    out.pixels[i + 1] += background.g * keep;
    out.pixels[i + 2] += background.b * keep;
    out.pixels[i + 3] = 1.0f;
  }
  return out;
}

std::vector<std::uint8_t> to_srgb8_rgba(const RgbaImage& image) {
  std::vector<std::uint8_t> out(image.pixels.size());
  auto quantise = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  for (std::size_t i = 0; i < image.pixels.size(); i += 4) {
    const float alpha = image.pixels[i + 3];
    for (int c = 0; c < 3; ++c) {
      const float straight = alpha > 0 ? image.pixels[i + c] / alpha : 0.0f;  // un-premultiply
      out[i + c] = quantise(linear_to_srgb(straight));
    }
    out[i + 3] = quantise(alpha);
  }
  return out;
}

}  // namespace gesturegen::image
