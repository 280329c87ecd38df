#pragma once
// Anti-aliased shapes drawn into a CoverageMask. Coverage comes from the distance of each pixel
// centre to the shape's outline: a pixel whose centre lies half a pixel inside is fully covered,
// half a pixel outside not at all, linear between — a box-filter approximation that keeps thick
// lines of any slope the same apparent width. Coordinates are in pixels (rgba_image.h).
#include "core/image/rgba_image.h"

namespace gesturegen::image {

struct Point {
  float x = 0, y = 0;
};

// A line from a to b with round caps, `width` pixels wide.
void stroke_segment(CoverageMask& mask, Point a, Point b, float width);

// A filled disc of the given radius in pixels.
void fill_disc(CoverageMask& mask, Point centre, float radius);

// An axis-aligned filled rectangle [x0, x1) × [y0, y1); fractional edges get partial coverage.
void fill_rect(CoverageMask& mask, float x0, float y0, float x1, float y1);

}  // namespace gesturegen::image
