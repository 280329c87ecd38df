#include "core/figure/motion_distribution_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "core/image/bitmap_font.h"
#include "core/image/shapes.h"
#include "core/metrics/motion_statistics.h"

namespace gesturegen::figure {

namespace {

// Geometry in pixels; text is the 5×7 font at scale 2 (12 px per character, 14 px tall).
constexpr int kFontScale = 2, kMargin = 16, kLegendHeight = 30, kTitleHeight = 26;
constexpr int kAxisLabelWidth = 52, kPlotWidth = 440, kPlotHeight = 220, kTickHeight = 24, kAxisTitleHeight = 24;
constexpr int kPanelGap = 36;
constexpr int kSpeedBins = 25;
constexpr double kRaiseBinDeg = 5.0;

struct Panel {
  std::string title, axis_title;
  double upper = 0;  // bins cover [0, upper); the last also takes larger values
  int bins = 0;
  double tick_step = 0;  // labelled x ticks at multiples of this, up to `upper`
  double marker = -1;  // a dashed reference line at this x (none when negative)
  std::vector<std::vector<double>> values;  // per motion
};

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(std::floor(fraction * double(values.size() - 1)))];
}

double round_up(double value, double step) { return std::max(step, std::ceil(value / step) * step); }

std::vector<double> shares(const std::vector<double>& values, const Panel& panel) {
  std::vector<double> counts(panel.bins, 0.0);
  for (double v : values) {
    const int bin = std::clamp(static_cast<int>(std::floor(v / panel.upper * panel.bins)), 0, panel.bins - 1);
    counts[bin] += 1.0;
  }
  for (double& c : counts) c /= std::max<double>(1.0, double(values.size()));
  return counts;
}

const std::vector<image::LinearColor>& series_colors() {
  static const std::vector<image::LinearColor> colors = {image::srgb8(0x48, 0x78, 0xcf), image::srgb8(0xe5, 0x98, 0x4a),
                                                         image::srgb8(0x6a, 0xa8, 0x4f), image::srgb8(0x9b, 0x59, 0xb6)};
  return colors;
}

std::string number_label(double value, const char* suffix) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0f%s", value, suffix);
  return buffer;
}

// Draws one panel with its plot area's top-left corner at (left, top).
void draw_panel(image::RgbaImage& picture, const Panel& panel, float left, float top) {
  image::CoverageMask ink(picture.width, picture.height), bars(picture.width, picture.height);
  const image::LinearColor ink_color = image::srgb8(0x22, 0x22, 0x22), grid = image::srgb8(0xdd, 0xdd, 0xdd);
  const float bottom = top + kPlotHeight, right = left + kPlotWidth;
  const float bin_width = float(kPlotWidth) / float(panel.bins);
  const int motions = static_cast<int>(panel.values.size());

  std::vector<std::vector<double>> per_motion;
  double highest = 0;
  for (const auto& values : panel.values) {
    per_motion.push_back(shares(values, panel));
    highest = std::max(highest, *std::max_element(per_motion.back().begin(), per_motion.back().end()));
  }
  // Rounded so that the labelled half-way line is a whole percentage.
  const double y_max = round_up(100.0 * highest, highest > 0.2 ? 10.0 : 2.0) / 100.0;
  auto y_of = [&](double share) { return bottom - float(share / y_max) * kPlotHeight; };
  auto x_of = [&](double value) { return left + float(std::min(value, panel.upper) / panel.upper) * kPlotWidth; };

  // Grid lines at a quarter of the height each, labelled on the left.
  image::CoverageMask grid_mask(picture.width, picture.height);
  for (int q = 1; q <= 4; ++q) image::stroke_segment(grid_mask, {left, y_of(y_max * q / 4)}, {right, y_of(y_max * q / 4)}, 1.0f);
  image::composite(picture, grid_mask, grid);
  for (int q = 0; q <= 4; q += 2) {
    const std::string label = number_label(100.0 * y_max * q / 4, "%");
    image::draw_text(ink, label, static_cast<int>(left) - 8 - image::text_width(label, kFontScale),
                     static_cast<int>(y_of(y_max * q / 4)) - image::text_height(kFontScale) / 2, kFontScale);
  }

  for (int m = 0; m < motions; ++m) {
    bars.clear();
    const float bar_width = (bin_width - 2.0f) / float(motions);
    for (int b = 0; b < panel.bins; ++b) {
      const float x0 = left + b * bin_width + 1.0f + m * bar_width;
      image::fill_rect(bars, x0, y_of(per_motion[m][b]), x0 + bar_width, bottom);
    }
    image::composite(picture, bars, series_colors()[m % series_colors().size()]);
  }
  for (int m = 0; m < motions; ++m) {  // each motion's mean, over the bars
    bars.clear();
    const auto& values = panel.values[m];
    const double mean = values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
    image::stroke_segment(bars, {x_of(mean), top}, {x_of(mean), bottom}, 2.0f);
    image::composite(picture, bars, series_colors()[m % series_colors().size()]);
  }
  if (panel.marker >= 0) {
    for (float y = top; y < bottom; y += 10.0f)
      image::stroke_segment(ink, {x_of(panel.marker), y}, {x_of(panel.marker), std::min(bottom, y + 5.0f)}, 1.0f);
  }

  image::stroke_segment(ink, {left, bottom}, {right, bottom}, 1.5f);
  image::stroke_segment(ink, {left, top}, {left, bottom}, 1.5f);
  const int ticks = static_cast<int>(std::lround(panel.upper / panel.tick_step));
  for (int tick = 0; tick <= ticks; ++tick) {
    const double value = panel.tick_step * tick;
    const float x = x_of(value);
    image::stroke_segment(ink, {x, bottom}, {x, bottom + 5}, 1.0f);
    const std::string label = number_label(value, tick == ticks ? "+" : "");
    image::draw_text(ink, label, static_cast<int>(x) - image::text_width(label, kFontScale) / 2,
                     static_cast<int>(bottom) + 8, kFontScale);
  }
  image::draw_text(ink, panel.axis_title,
                   static_cast<int>(left + kPlotWidth / 2.0f) - image::text_width(panel.axis_title, kFontScale) / 2,
                   static_cast<int>(bottom) + kTickHeight + 6, kFontScale);
  image::draw_text(ink, panel.title, static_cast<int>(left), static_cast<int>(top) - kTitleHeight + 4, kFontScale);
  image::composite(picture, ink, ink_color);
}

}  // namespace

image::RgbaImage draw_motion_distributions(const std::vector<LabelledMotion>& motions) {
  Panel speed{"ARM SPEED PER FRAME STEP", "DEG/S", 0, kSpeedBins, 0, -1, {}};
  Panel raise{"UPPER-ARM RAISE, BOTH ARMS", "DEG FROM STRAIGHT DOWN", 0, 0, 30.0, kRaisedAboveDeg, {}};
  std::vector<double> all_speeds;
  double largest_raise = 0;
  for (const LabelledMotion& motion : motions) {
    speed.values.push_back(motion.samples->arm_speed_deg_s());
    raise.values.push_back(motion.samples->upper_arm_raise_deg());
    all_speeds.insert(all_speeds.end(), speed.values.back().begin(), speed.values.back().end());
    for (double r : raise.values.back()) largest_raise = std::max(largest_raise, r);
  }
  speed.upper = round_up(percentile(all_speeds, 0.98), 50.0);
  speed.tick_step = speed.upper <= 300.0 ? 50.0 : 100.0;
  speed.upper = round_up(speed.upper, speed.tick_step);
  raise.upper = std::max(90.0, round_up(largest_raise, 30.0));
  raise.bins = static_cast<int>(std::lround(raise.upper / kRaiseBinDeg));

  const int panel_width = kAxisLabelWidth + kPlotWidth;
  const int width = 2 * kMargin + 2 * panel_width + kPanelGap;
  const int height = 2 * kMargin + kLegendHeight + kTitleHeight + kPlotHeight + kTickHeight + kAxisTitleHeight;
  image::RgbaImage picture(width, height);
  const float plot_top = float(kMargin + kLegendHeight + kTitleHeight);
  draw_panel(picture, speed, float(kMargin + kAxisLabelWidth), plot_top);
  draw_panel(picture, raise, float(kMargin + panel_width + kPanelGap + kAxisLabelWidth), plot_top);

  // Legend: a swatch and the label of each motion, left to right.
  int x = kMargin + kAxisLabelWidth;
  image::CoverageMask mask(width, height);
  for (std::size_t m = 0; m < motions.size(); ++m) {
    mask.clear();
    image::fill_rect(mask, float(x), float(kMargin), float(x + 14), float(kMargin + 14));
    image::composite(picture, mask, series_colors()[m % series_colors().size()]);
    mask.clear();
    image::draw_text(mask, motions[m].label, x + 20, kMargin, kFontScale);
    image::composite(picture, mask, image::srgb8(0x22, 0x22, 0x22));
    x += 20 + image::text_width(motions[m].label, kFontScale) + 28;
  }
  return image::flattened(picture, image::srgb8(255, 255, 255));
}

}  // namespace gesturegen::figure
