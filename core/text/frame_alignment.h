#pragma once
// One word per frame (DESIGN §4): frame f (time f / fps seconds) takes the word whose
// [start, end) covers that time; frames no word covers take the pad token.
//
// Exactly: frame f takes word w when w.start_s ≤ f/fps + kFrameTimeSlack_s < w.end_s. The slack
// of 1 µs makes a boundary written on a frame time (0.2 s at 15 fps, frame 3) belong to the word
// that STARTS there even when the file rounded it a hair late (0.2000000001). Where words
// overlap (allowed in JSON), the later word in the transcript wins. Zero-length words cover no
// frame.
#include <string>
#include <vector>

#include "core/text/timed_word.h"

namespace gesturegen {

inline const std::string kPadToken = "";  // a frame in silence
constexpr double kFrameTimeSlack_s = 1e-6;

// Returns frame_count words (kPadToken where silent). Throws InputError for frame_count < 0 or
// fps that is not a positive finite number, or a word with non-finite times.
std::vector<std::string> words_per_frame(const Transcript& words, int frame_count, double fps = 15.0);

}  // namespace gesturegen
