#pragma once
// One word per frame (DESIGN §4): frame f (time f / fps seconds) takes the word whose
// [start, end) covers that time; frames no word covers take the pad token.
#include <string>
#include <vector>

#include "core/text/timed_word.h"

namespace gesturegen {

inline const std::string kPadToken = "";  // a frame in silence

// Returns frame_count words (kPadToken where silent).
std::vector<std::string> words_per_frame(const Transcript& words, int frame_count, double fps = 15.0);

}  // namespace gesturegen
