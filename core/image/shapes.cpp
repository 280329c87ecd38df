#include "core/image/shapes.h"

#include <algorithm>
#include <cmath>

namespace gesturegen::image {

namespace {

float distance_to_segment(float px, float py, Point a, Point b) {
  const float dx = b.x - a.x, dy = b.y - a.y;
  const float length2 = dx * dx + dy * dy;
  float t = length2 > 0 ? ((px - a.x) * dx + (py - a.y) * dy) / length2 : 0.0f;
  t = std::clamp(t, 0.0f, 1.0f);
  const float cx = a.x + t * dx - px, cy = a.y + t * dy - py;
  return std::sqrt(cx * cx + cy * cy);
}

}  // namespace

void stroke_segment(CoverageMask& mask, Point a, Point b, float width) {
  const float radius = 0.5f * width;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x, b.x) - radius - 1)));
  const int x1 = std::min(mask.width - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + radius + 1)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y, b.y) - radius - 1)));
  const int y1 = std::min(mask.height - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + radius + 1)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const float d = distance_to_segment(x + 0.5f, y + 0.5f, a, b);
      mask.cover(x, y, std::clamp(radius + 0.5f - d, 0.0f, 1.0f));
    }
}

void fill_disc(CoverageMask& mask, Point centre, float radius) {
  stroke_segment(mask, centre, centre, 2.0f * radius);
}

void fill_rect(CoverageMask& mask, float x0, float y0, float x1, float y1) {
  // Coverage of a pixel = overlap length in x times overlap length in y.
  const int px0 = std::max(0, static_cast<int>(std::floor(x0)));
  const int px1 = std::min(mask.width - 1, static_cast<int>(std::ceil(x1)) - 1);
  const int py0 = std::max(0, static_cast<int>(std::floor(y0)));
  const int py1 = std::min(mask.height - 1, static_cast<int>(std::ceil(y1)) - 1);
  for (int y = py0; y <= py1; ++y) {
    const float cover_y = std::min<float>(y + 1, y1) - std::max<float>(y, y0);
    for (int x = px0; x <= px1; ++x) {
      const float cover_x = std::min<float>(x + 1, x1) - std::max<float>(x, x0);
      mask.cover(x, y, std::clamp(cover_x, 0.0f, 1.0f) * std::clamp(cover_y, 0.0f, 1.0f));
    }
  }
}

}  // namespace gesturegen::image
