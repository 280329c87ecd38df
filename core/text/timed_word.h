#pragma once
// A transcript is a list of words with their times in seconds from the start of the audio.
#include <string>
#include <vector>

namespace gesturegen {

struct TimedWord {
  std::string word;   // UTF-8, as spoken (no punctuation handling here)
  double start_s = 0; // seconds, inclusive
  double end_s = 0;   // seconds, exclusive; end_s >= start_s
};

using Transcript = std::vector<TimedWord>;

}  // namespace gesturegen
