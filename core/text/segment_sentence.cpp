#include "core/text/segment_sentence.h"

#include "core/text/frame_alignment.h"

namespace gesturegen {

std::string segment_sentence(const std::vector<std::string>& frame_words) {
  std::string sentence;
  const std::string* previous = nullptr;
  for (const std::string& word : frame_words) {
    const bool repeat = previous && *previous == word;
    previous = &word;
    if (repeat || word == kPadToken) continue;
    if (!sentence.empty()) sentence += ' ';
    sentence += word;
  }
  return sentence;
}

}  // namespace gesturegen
