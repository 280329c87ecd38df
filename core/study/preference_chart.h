#pragma once
// The paper's Fig. 8: one stacked horizontal bar per pair of conditions — the share of raters
// preferring the first condition (left segment, labelled on the left), "no preference" (grey,
// middle, when any) and the second (right segment, labelled on the right), with percentages in
// the segments. The same geometry is written as SVG (text, scalable) and drawn as a raster
// image for PNG (the built-in 5×7 font).
#include <string>

#include "core/image/rgba_image.h"
#include "core/study/preference_analysis.h"

namespace gesturegen::study {

// `question` is one of study_questions() present in the report.
std::string preference_chart_svg(const PreferenceReport& report, const std::string& question);
image::RgbaImage preference_chart_image(const PreferenceReport& report, const std::string& question);

}  // namespace gesturegen::study
