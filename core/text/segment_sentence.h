#pragma once
// A segment's words as the sentence a sentence encoder reads (the MiniLM featuriser): the words
// come one per frame (frame_alignment.h), so a run of equal consecutive frames is one spoken
// word; pads (silence) are dropped; the words are joined by single spaces, in order, as they
// are written in the transcript (case and punctuation kept: the tokenizer normalises them).
//   {"", "I", "I", "think", "", "", "so", "so"} → "I think so";  all pads → "".
// A word said twice in a row with no pause between is indistinguishable from one long word at
// 15 fps, so it appears once — as in the hashed featuriser.
#include <string>
#include <vector>

namespace gesturegen {

std::string segment_sentence(const std::vector<std::string>& frame_words);

}  // namespace gesturegen
