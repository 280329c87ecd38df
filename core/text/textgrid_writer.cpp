#include "core/text/textgrid_writer.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/text/utf8_text.h"

namespace gesturegen {

namespace {

struct Interval {
  double start_s, end_s;
  std::string text;
};

// Praat doubles a quote inside a string.
std::string praat_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

}  // namespace

std::string textgrid_text(const Transcript& words, double duration_s, const std::string& destination) {
  std::vector<Interval> intervals;
  double cursor = 0;
  for (size_t i = 0; i < words.size(); ++i) {
    const TimedWord& w = words[i];
    const std::string field = "[" + std::to_string(i) + "]";
    if (!std::isfinite(w.start_s) || !std::isfinite(w.end_s) || w.start_s < 0 || w.end_s < w.start_s)
      throw InputError(destination, field, "has times that are not finite, negative or end before they start");
    if (find_invalid_utf8(w.word) != std::string::npos) throw InputError(destination, field + ".word", "is not valid UTF-8");
    const double start = std::max(w.start_s, cursor);
    if (w.end_s <= start) continue;  // no length left: Praat cannot hold it
    if (start > cursor) intervals.push_back({cursor, start, ""});
    intervals.push_back({start, w.end_s, w.word});
    cursor = w.end_s;
  }
  const double end = std::max(duration_s, cursor);
  if (!std::isfinite(end)) throw InputError(destination, "duration", "is not a finite number of seconds");
  if (end > cursor || intervals.empty()) intervals.push_back({cursor, end, ""});

  std::string text = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n";
  text += "xmin = 0\nxmax = " + number(end) + "\ntiers? <exists>\nsize = 1\nitem []:\n";
  text += "    item [1]:\n        class = \"IntervalTier\"\n        name = \"words\"\n";
  text += "        xmin = 0\n        xmax = " + number(end) + "\n";
  text += "        intervals: size = " + std::to_string(intervals.size()) + "\n";
  for (size_t k = 0; k < intervals.size(); ++k) {
    text += "        intervals [" + std::to_string(k + 1) + "]:\n";
    text += "            xmin = " + number(intervals[k].start_s) + "\n";
    text += "            xmax = " + number(intervals[k].end_s) + "\n";
    text += "            text = " + praat_string(intervals[k].text) + "\n";
  }
  return text;
}

void write_textgrid(const std::filesystem::path& path, const Transcript& words, double duration_s) {
  const std::string text = textgrid_text(words, duration_s, path.string());
  write_text_atomically(path, text);
}

}  // namespace gesturegen
