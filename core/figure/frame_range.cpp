#include "core/figure/frame_range.h"

#include "core/common/input_error.h"
#include "core/common/whole_number.h"

namespace gesturegen::figure {

std::vector<int> FrameRange::frames() const {
  std::vector<int> out;
  for (int f = begin; f < end; f += step) out.push_back(f);
  return out;
}

namespace {

int parse_int(std::string_view part, const std::string& source, std::string_view whole) {
  const std::optional<int> value = whole_number(part);
  if (!value) throw InputError(source, "", "'" + std::string(whole) + "' is not a:b or a:b:step with whole numbers");
  return *value;
}

}  // namespace

FrameRange parse_frame_range(std::string_view text, const std::string& source) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t colon = text.find(':', start);
    parts.push_back(text.substr(start, colon == std::string_view::npos ? std::string_view::npos : colon - start));
    if (colon == std::string_view::npos) break;
    start = colon + 1;
  }
  if (parts.size() != 2 && parts.size() != 3)
    throw InputError(source, "", "'" + std::string(text) + "' is not a:b or a:b:step");
  FrameRange range;
  range.begin = parse_int(parts[0], source, text);
  range.end = parse_int(parts[1], source, text);
  range.step = parts.size() == 3 ? parse_int(parts[2], source, text) : 1;
  if (range.begin < 0) throw InputError(source, "", "the first frame must not be negative");
  if (range.end <= range.begin)
    throw InputError(source, "", "the end (" + std::to_string(range.end) +
                                     ", exclusive) must come after the start (" + std::to_string(range.begin) + ")");
  if (range.step <= 0) throw InputError(source, "", "the step must be positive");
  return range;
}

FrameRange whole_clip_range(int frame_count, int max_frames) {
  FrameRange range;
  range.end = frame_count;
  range.step = std::max(1, (frame_count + max_frames - 1) / max_frames);
  return range;
}

}  // namespace gesturegen::figure
