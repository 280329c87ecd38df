#pragma once
// A selection of frames of a clip, written "a:b:step" (or "a:b", step 1): frames a, a+step, …
// below b — the half-open range of a Python slice. Frames are indices at the clip's own fps.
#include <string>
#include <string_view>
#include <vector>

namespace gesturegen::figure {

struct FrameRange {
  int begin = 0;  // first frame
  int end = 0;    // one past the last frame that may be chosen
  int step = 1;   // > 0

  std::vector<int> frames() const;  // begin, begin+step, … < end
};

// Parses "a:b:step" / "a:b". Throws InputError(source, "", …) for anything else, for b ≤ a and
// for a step ≤ 0.
FrameRange parse_frame_range(std::string_view text, const std::string& source);

// The default when none is given: the whole clip of `frame_count` frames, with a step that shows
// at most `max_frames` poses.
FrameRange whole_clip_range(int frame_count, int max_frames = 8);

}  // namespace gesturegen::figure
