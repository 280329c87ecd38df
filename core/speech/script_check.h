#pragma once
// Does a script match the recording? The aligner places any script somewhere, so its answer is
// checked against what the recogniser hears without the script: the two word sequences are
// matched by edit distance (lower case), and
//   • a run of kMismatchRunWords or more consecutive script words none of which the recogniser
//     heard is script text the audio lacks (a wrong file, a sentence that was not said);
//   • a run of kMismatchRunWords or more consecutive recognised words the script lacks is
//     speech the script is missing;
//   • when fewer than kMinimumHeardShare of the script's words were heard at all, the script is
//     not this recording's.
// The recogniser misses words in real speech (measured: 34 % word error rate on conversational
// speech), so isolated misses are normal; only long runs or a low share mean a mismatch.
#include <string>
#include <vector>

#include "core/text/timed_word.h"

namespace gesturegen {

constexpr int kMismatchRunWords = 15;
constexpr double kMinimumHeardShare = 0.35;

struct WordRun {
  size_t first = 0, end = 0;      // indices [first, end) into the script or the recognised words
  double start_s = 0, end_s = 0;  // where in the audio (seconds)
};

struct ScriptCheck {
  size_t script_words = 0;
  size_t heard_words = 0;                 // script words the recogniser also heard, in order
  std::vector<WordRun> unheard_script;    // runs of script words not heard
  std::vector<WordRun> unscripted_speech; // runs of recognised words the script lacks
  double heard_share() const { return script_words ? double(heard_words) / double(script_words) : 1.0; }
  bool matches() const {
    return unheard_script.empty() && unscripted_speech.empty() && heard_share() >= kMinimumHeardShare;
  }
};

// `script`: the script's words with the times the aligner gave them (for locating runs; any
// times when the alignment failed); `recognised`: recognise_speech's words.
ScriptCheck check_script(const Transcript& script, const Transcript& recognised);

}  // namespace gesturegen
