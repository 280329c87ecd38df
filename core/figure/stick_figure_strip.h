#pragma once
// The paper's Fig. 5/6 style figure: stick figures of selected frames of several clips, one row
// per clip, frames left to right, frame numbers underneath, and optionally a "stacked" cell at
// the end of each row with every pose of the range overlaid translucently (how much the
// gestures move).
//
// View: from the front, as a listener facing the speaker sees them — the character's left hand
// is on the image's right. Poses are drawn from the clip's vectors in the glTF frame (up +y,
// left +x) with the ted10 mean bone lengths, the spine joint at a fixed point of every cell.
//
// Layout (pixels; u = pixels_per_unit = cell_height / 2, s = font scale):
//   margin m = 8 around everything; per row, a title line of height 7s + 6 (the clip's label),
//   then cells of cell_width = 2.2u × cell_height = 2u, then a label line of 7s + 6 (frame
//   numbers; "a-b" under the stacked cell, which follows a gap of u/5).
//   In a cell whose top-left is (cx, cy), a joint at glTF (x, y) is drawn at
//   (cx + 1.1u + x·u, cy + 1.25u − y·u): the window shows x ∈ [−1.1, 1.1], y ∈ [−0.75, 1.25].
// The image is transparent where nothing is drawn (alpha 0), linear light, premultiplied.
#include <string>
#include <vector>

#include "core/data/clip.h"
#include "core/figure/frame_range.h"
#include "core/image/rgba_image.h"
#include "core/image/shapes.h"

namespace gesturegen::figure {

struct StripRow {
  std::string label;   // drawn above the row (the 5×7 font: upper case, digits, some marks)
  PoseSequence poses;  // ted10 direction vectors in the glTF frame
};

// A clip's poses in the glTF frame, labelled, ready for a strip.
StripRow strip_row(const Clip& clip, std::string label);

struct StripStyle {
  int cell_height = 200;  // pixels; sets pixels_per_unit = cell_height / 2
  bool stacked = false;
};

class StripLayout {
 public:
  StripLayout(const StripStyle& style, int rows, int frame_columns);

  float pixels_per_unit() const { return unit_; }
  int font_scale() const { return font_scale_; }
  int cell_width() const { return cell_width_; }
  int cell_height() const { return cell_height_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Top-left corner of the cell; column == frame_columns is the stacked cell.
  image::Point cell_origin(int row, int column) const;
  // Where a glTF-frame point of a pose (spine at the origin) lands in that cell.
  image::Point project(int row, int column, float x_gltf, float y_gltf) const;
  // The top of the label line under the cells of a row.
  int label_top(int row) const;
  int title_top(int row) const;

 private:
  float unit_;
  int font_scale_, cell_width_, cell_height_, title_height_, label_height_, stacked_gap_;
  int frame_columns_, width_, height_;
};

// Draws the figure. Every row must have more than the last frame of `range` (checked by the
// caller, which knows the file names: see check_range_fits).
image::RgbaImage draw_stick_figure_strips(const std::vector<StripRow>& rows, const FrameRange& range,
                                          const StripStyle& style);

// Throws InputError(source, "--frames", …) when the range reaches past the clip's last frame.
void check_range_fits(const FrameRange& range, Eigen::Index frame_count, const std::string& source);

}  // namespace gesturegen::figure
