#include "core/gesture_memory/spoken_words.h"

#include "core/text/frame_alignment.h"

namespace gesturegen {

std::vector<SpokenWord> spoken_words(const std::vector<std::string>& frame_words) {
  std::vector<SpokenWord> words;
  for (int f = 0; f < int(frame_words.size()); ++f) {
    const std::string& word = frame_words[size_t(f)];
    if (word == kPadToken) continue;
    if (!words.empty() && words.back().end == f && words.back().word == word) {
      words.back().end = f + 1;
      continue;
    }
    words.push_back({word, f, f + 1});
  }
  return words;
}

std::vector<WordRange> context_phrases(const std::vector<SpokenWord>& words) {
  std::vector<WordRange> phrases;
  for (size_t i = 0; i < words.size(); ++i) {
    const bool starts = phrases.empty() || words[i].onset - words[i - 1].end >= kPhrasePauseFrames ||
                        phrases.back().end - phrases.back().begin >= kPhraseMaxWords;
    if (starts) phrases.push_back({i, i});
    phrases.back().end = i + 1;
  }
  return phrases;
}

}  // namespace gesturegen
