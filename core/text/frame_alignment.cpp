#include "core/text/frame_alignment.h"

#include <algorithm>
#include <cmath>

#include "core/common/input_error.h"

namespace gesturegen {

std::vector<std::string> words_per_frame(const Transcript& words, int frame_count, double fps) {
  if (frame_count < 0) throw InputError("frame_count", "", "must be ≥ 0, got " + std::to_string(frame_count));
  if (!(fps > 0) || !std::isfinite(fps)) throw InputError("fps", "", "must be a positive number, got " + std::to_string(fps));
  std::vector<std::string> frames(static_cast<size_t>(frame_count), kPadToken);
  // The one definition of "covers"; the first-frame estimate below is only a starting point.
  auto frame_time = [fps](long f) { return static_cast<double>(f) / fps + kFrameTimeSlack_s; };
  for (size_t i = 0; i < words.size(); ++i) {
    const TimedWord& word = words[i];
    if (!std::isfinite(word.start_s) || !std::isfinite(word.end_s))
      throw InputError("transcript", "[" + std::to_string(i) + "]", "has a time that is not a finite number");
    if (word.end_s <= word.start_s || word.end_s <= 0) continue;
    const double first_estimate = std::clamp(std::ceil((word.start_s - kFrameTimeSlack_s) * fps), 0.0,
                                             static_cast<double>(frame_count));
    long f = static_cast<long>(first_estimate);
    while (f > 0 && frame_time(f - 1) >= word.start_s) --f;
    while (f < frame_count && frame_time(f) < word.start_s) ++f;
    for (; f < frame_count && frame_time(f) < word.end_s; ++f) frames[static_cast<size_t>(f)] = word.word;
  }
  return frames;
}

}  // namespace gesturegen
