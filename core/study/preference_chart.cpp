#include "core/study/preference_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/common/markup_escape.h"
#include "core/image/bitmap_font.h"
#include "core/image/shapes.h"

namespace gesturegen::study {

namespace {

// Geometry shared by both outputs, in pixels.
constexpr int kFontScale = 2;                 // raster text: 12 px per character, 14 px tall
constexpr int kMargin = 16, kBarWidth = 480, kRowHeight = 34, kBarHeight = 22, kGap = 12;
constexpr int kTitleHeight = 36;

struct Segment {
  double from, to;  // fractions of the bar, 0 … 1
  const char* color;
  image::LinearColor linear;
  double percent;
};

struct Row {
  std::string left_label, right_label;
  std::vector<Segment> segments;
};

const std::string& title_of(const std::string& question) {
  static const std::map<std::string, std::string> titles = {
      {"diversity", "More diverse gestures"}, {"human_likeness", "More human-like"}, {"smoothness", "Smoother"}};
  return titles.at(question);
}

struct Chart {
  std::vector<Row> rows;
  int label_width = 0, right_label_width = 0, width = 0, height = 0;
  int bar_left() const { return kMargin + label_width + kGap; }
  int row_top(int row) const { return kMargin + kTitleHeight + row * kRowHeight; }
};

Chart layout(const PreferenceReport& report, const std::string& question) {
  Chart chart;
  const std::vector<PairTally>& tallies = report.tallies.at(question);
  for (const PairTally& t : tallies) {
    Row row;
    row.left_label = report.labels.at(t.first);
    row.right_label = report.labels.at(t.second);
    const double n = std::max(1, t.answered());
    const double a = t.first_count / n, same = t.same_count / n;
    row.segments.push_back({0.0, a, "#4878cf", image::srgb8(0x48, 0x78, 0xcf), 100.0 * a});
    if (t.same_count) row.segments.push_back({a, a + same, "#bbbbbb", image::srgb8(0xbb, 0xbb, 0xbb), 100.0 * same});
    row.segments.push_back({a + same, t.answered() ? 1.0 : 1.0, "#e5984a", image::srgb8(0xe5, 0x98, 0x4a),
                            100.0 * t.second_count / n});
    chart.label_width = std::max(chart.label_width, image::text_width(row.left_label, kFontScale));
    chart.right_label_width = std::max(chart.right_label_width, image::text_width(row.right_label, kFontScale));
    chart.rows.push_back(row);
  }
  chart.width = 2 * kMargin + chart.label_width + kGap + kBarWidth + kGap + chart.right_label_width;
  chart.height = 2 * kMargin + kTitleHeight + static_cast<int>(chart.rows.size()) * kRowHeight;
  return chart;
}

std::string percent_label(double percent) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%.0f%%", percent);
  return buffer;
}


}  // namespace

std::string preference_chart_svg(const PreferenceReport& report, const std::string& question) {
  const Chart chart = layout(report, question);
  char buffer[512];
  std::string svg;
  std::snprintf(buffer, sizeof buffer,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
                "font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"14\">\n"
                "<rect width=\"100%%\" height=\"100%%\" fill=\"#ffffff\"/>\n",
                chart.width, chart.height, chart.width, chart.height);
  svg += buffer;
  std::snprintf(buffer, sizeof buffer, "<text x=\"%d\" y=\"%d\" font-size=\"16\" font-weight=\"bold\">", kMargin,
                kMargin + 18);
  svg += buffer + escape_markup(title_of(question) + " (" + std::to_string(report.raters) + " raters)") + "</text>\n";
  for (std::size_t r = 0; r < chart.rows.size(); ++r) {
    const Row& row = chart.rows[r];
    const int top = chart.row_top(static_cast<int>(r));
    const double text_y = top + kBarHeight / 2.0 + 5;
    std::snprintf(buffer, sizeof buffer, "<g class=\"pair\">\n<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">",
                  chart.bar_left() - kGap, text_y);
    svg += buffer + escape_markup(row.left_label) + "</text>\n";
    for (const Segment& segment : row.segments) {
      const double x = chart.bar_left() + segment.from * kBarWidth, w = (segment.to - segment.from) * kBarWidth;
      std::snprintf(buffer, sizeof buffer,
                    "<rect x=\"%.2f\" y=\"%d\" width=\"%.2f\" height=\"%d\" fill=\"%s\" data-percent=\"%.2f\"/>\n", x,
                    top, w, kBarHeight, segment.color, segment.percent);
      svg += buffer;
      if (w >= 36) {
        std::snprintf(buffer, sizeof buffer, "<text x=\"%.2f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#ffffff\">%s</text>\n",
                      x + w / 2, text_y, percent_label(segment.percent).c_str());
        svg += buffer;
      }
    }
    std::snprintf(buffer, sizeof buffer, "<text x=\"%d\" y=\"%.1f\">", chart.bar_left() + kBarWidth + kGap, text_y);
    svg += buffer + escape_markup(row.right_label) + "</text>\n</g>\n";
  }
  svg += "</svg>\n";
  return svg;
}

image::RgbaImage preference_chart_image(const PreferenceReport& report, const std::string& question) {
  const Chart chart = layout(report, question);
  image::RgbaImage picture(chart.width, chart.height);
  image::CoverageMask mask(chart.width, chart.height);
  const int text_height = image::text_height(kFontScale);
  const image::LinearColor ink = image::srgb8(0x22, 0x22, 0x22), white = image::srgb8(255, 255, 255);
  image::draw_text(mask, title_of(question) + " (" + std::to_string(report.raters) + " raters)", kMargin, kMargin + 4,
                   kFontScale);
  for (std::size_t r = 0; r < chart.rows.size(); ++r) {
    const Row& row = chart.rows[r];
    const int top = chart.row_top(static_cast<int>(r));
    const int text_top = top + (kBarHeight - text_height) / 2;
    image::draw_text(mask, row.left_label, chart.bar_left() - kGap - image::text_width(row.left_label, kFontScale),
                     text_top, kFontScale);
    image::draw_text(mask, row.right_label, chart.bar_left() + kBarWidth + kGap, text_top, kFontScale);
  }
  image::composite(picture, mask, ink);
  for (std::size_t r = 0; r < chart.rows.size(); ++r) {
    const int top = chart.row_top(static_cast<int>(r));
    for (const Segment& segment : chart.rows[r].segments) {
      mask.clear();
      const float x0 = static_cast<float>(chart.bar_left() + segment.from * kBarWidth);
      const float x1 = static_cast<float>(chart.bar_left() + segment.to * kBarWidth);
      image::fill_rect(mask, x0, static_cast<float>(top), x1, static_cast<float>(top + kBarHeight));
      image::composite(picture, mask, segment.linear);
      const std::string label = percent_label(segment.percent);
      const int width = image::text_width(label, kFontScale);
      if (x1 - x0 >= width + 8) {
        mask.clear();
        image::draw_text(mask, label, static_cast<int>(std::lround((x0 + x1) / 2 - width / 2.0)),
                         top + (kBarHeight - text_height) / 2, kFontScale);
        image::composite(picture, mask, white);
      }
    }
  }
  return image::flattened(picture, white);
}

}  // namespace gesturegen::study
