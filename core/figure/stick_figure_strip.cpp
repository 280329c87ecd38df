#include "core/figure/stick_figure_strip.h"

#include <algorithm>
#include <cmath>

#include "core/common/input_error.h"
#include "core/figure/stick_pose.h"
#include "core/image/bitmap_font.h"
#include "core/skeleton/direction_vectors.h"

namespace gesturegen::figure {

using image::CoverageMask;
using image::LinearColor;
using image::Point;

namespace {

const LinearColor kTextColor = image::srgb8(0x22, 0x22, 0x22);

// Draws one pose of a row into its cell.
void draw_cell_pose(std::vector<CoverageMask>& masks, const StripLayout& layout, const PoseSequence& poses,
                    int frame, int row, int column) {
  const float line_width = std::max(1.5f, 0.03f * layout.pixels_per_unit());
  draw_pose(masks, joint_positions(poses, frame),
            [&](float x, float y) { return layout.project(row, column, x, y); }, line_width);
}

void draw_centred_text(CoverageMask& mask, const std::string& text, float centre_x, int top, int scale) {
  const int width = image::text_width(text, scale);
  image::draw_text(mask, text, static_cast<int>(std::lround(centre_x - width / 2.0f)), top, scale);
}

}  // namespace

StripRow strip_row(const Clip& clip, std::string label) {
  return {std::move(label), convert_frame(clip.dir_vecs, clip.frame, CoordinateFrame::Gltf)};
}

StripLayout::StripLayout(const StripStyle& style, int rows, int frame_columns)
    : unit_(style.cell_height / 2.0f), frame_columns_(frame_columns) {
  constexpr int kMargin = 8;
  font_scale_ = std::max(1, static_cast<int>(std::lround(unit_ / 50.0f)));
  cell_width_ = static_cast<int>(std::lround(2 * kPoseWindowHalfWidth * unit_));
  cell_height_ = style.cell_height;
  title_height_ = image::text_height(font_scale_) + 6;
  label_height_ = image::text_height(font_scale_) + 6;
  stacked_gap_ = style.stacked ? static_cast<int>(std::lround(unit_ / 5.0f)) : 0;
  const int columns = frame_columns + (style.stacked ? 1 : 0);
  width_ = 2 * kMargin + columns * cell_width_ + stacked_gap_;
  height_ = 2 * kMargin + rows * (title_height_ + cell_height_ + label_height_);
}

image::Point StripLayout::cell_origin(int row, int column) const {
  constexpr int kMargin = 8;
  const int x = kMargin + column * cell_width_ + (column >= frame_columns_ ? stacked_gap_ : 0);
  const int y = kMargin + row * (title_height_ + cell_height_ + label_height_) + title_height_;
  return {static_cast<float>(x), static_cast<float>(y)};
}

image::Point StripLayout::project(int row, int column, float x_gltf, float y_gltf) const {
  const Point origin = cell_origin(row, column);
  return {origin.x + (kPoseWindowHalfWidth + x_gltf) * unit_, origin.y + (kPoseWindowAbove - y_gltf) * unit_};
}

int StripLayout::label_top(int row) const {
  return static_cast<int>(cell_origin(row, 0).y) + cell_height_ + 3;
}

int StripLayout::title_top(int row) const {
  return static_cast<int>(cell_origin(row, 0).y) - title_height_ + 3;
}

void check_range_fits(const FrameRange& range, Eigen::Index frame_count, const std::string& source) {
  const std::vector<int> frames = range.frames();
  if (!frames.empty() && frames.back() >= frame_count)
    throw InputError(source, "--frames",
                     "frame " + std::to_string(frames.back()) + " is past the clip's last frame " +
                         std::to_string(frame_count - 1));
}

image::RgbaImage draw_stick_figure_strips(const std::vector<StripRow>& rows, const FrameRange& range,
                                          const StripStyle& style) {
  const std::vector<int> frames = range.frames();
  const StripLayout layout(style, static_cast<int>(rows.size()), static_cast<int>(frames.size()));
  image::RgbaImage figure(layout.width(), layout.height());
  std::vector<CoverageMask> masks = pose_masks(layout.width(), layout.height());
  CoverageMask text(layout.width(), layout.height());
  const int scale = layout.font_scale();

  for (int row = 0; row < static_cast<int>(rows.size()); ++row) {
    const PoseSequence& poses = rows[row].poses;
    image::draw_text(text, rows[row].label, static_cast<int>(layout.cell_origin(row, 0).x) + 4,
                     layout.title_top(row), scale);
    for (int column = 0; column < static_cast<int>(frames.size()); ++column) {
      draw_cell_pose(masks, layout, poses, frames[column], row, column);
      draw_centred_text(text, std::to_string(frames[column]),
                        layout.cell_origin(row, column).x + layout.cell_width() / 2.0f, layout.label_top(row), scale);
    }
    composite_pose(figure, masks, 1.0f);
    if (style.stacked) {
      // Every pose of the range, not only the sampled ones. Each is faint enough that the
      // overlay reads as a density: where the poses agree it darkens, where they spread it fades.
      const int last = std::min<int>(range.end, static_cast<int>(poses.rows()));
      const int count = last - range.begin;
      const float alpha = std::clamp(3.0f / std::max(count, 1), 0.05f, 0.6f);
      const int column = static_cast<int>(frames.size());
      for (int f = range.begin; f < last; ++f) {
        draw_cell_pose(masks, layout, poses, f, row, column);
        composite_pose(figure, masks, alpha);
      }
      draw_centred_text(text, std::to_string(range.begin) + "-" + std::to_string(last - 1),
                        layout.cell_origin(row, column).x + layout.cell_width() / 2.0f, layout.label_top(row), scale);
    }
  }
  image::composite(figure, text, kTextColor);
  return figure;
}

}  // namespace gesturegen::figure
