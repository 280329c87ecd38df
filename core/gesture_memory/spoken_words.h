#pragma once
// The spoken words of a clip as the gesture memory sees them (docs/model.md "The gesture memory"):
// one word per run of equal consecutive frame words (frames at 15 fps, words_per_frame's form),
// with its onset and end frame, and the phrases that give each word its context. Training reads
// a clip's words from its dataset segments and generation from the transcript, both through this
// one rule, so a word is keyed the same way in both.
#include <string>
#include <vector>

namespace gesturegen {

struct SpokenWord {
  std::string word;
  int onset = 0;  // first frame the word covers (15 fps)
  int end = 0;    // one past its last frame
};

// Pads (kPadToken) are silence. Two equal words with no pause between them read as one.
std::vector<SpokenWord> spoken_words(const std::vector<std::string>& frame_words);

// A word's context for its key: the phrase it is spoken in. A pause of at least
// kPhrasePauseFrames frames (1/3 s) ends a phrase, and so does reaching kPhraseMaxWords words, so
// a recognised monologue with no punctuation still cuts into sentence-sized pieces.
constexpr int kPhrasePauseFrames = 5;
constexpr size_t kPhraseMaxWords = 24;

struct WordRange {
  size_t begin = 0, end = 0;  // indices into the spoken words, end exclusive
};
std::vector<WordRange> context_phrases(const std::vector<SpokenWord>& words);

}  // namespace gesturegen
