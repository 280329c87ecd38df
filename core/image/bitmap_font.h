#pragma once
// A tiny built-in 5×7 pixel font (our own glyphs) for frame numbers and chart labels, so figures
// need no font files. Covers digits, A–Z (lower case is drawn as upper case), space and
// % - + : . , ( ) / _ # ?; any other character is drawn as '?'.
// Each glyph cell is 6×8 font pixels (one column and one row of spacing); `scale` makes each font
// pixel a scale × scale block of image pixels.
#include <string_view>

#include "core/image/rgba_image.h"

namespace gesturegen::image {

constexpr int kGlyphWidth = 5, kGlyphHeight = 7;
constexpr int kGlyphAdvance = 6, kLineAdvance = 8;

// True when font pixel (column, row) of the glyph for `c` is set; column < 5, row < 7 (row 0 top).
bool glyph_pixel(char c, int column, int row);

// The size in image pixels of `text` drawn at `scale`.
int text_width(std::string_view text, int scale);
inline int text_height(int scale) { return kGlyphHeight * scale; }

// Draws `text` with its top-left corner at (x, y) in image pixels.
void draw_text(CoverageMask& mask, std::string_view text, int x, int y, int scale);

}  // namespace gesturegen::image
