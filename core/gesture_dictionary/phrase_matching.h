#pragma once
// Where a dictionary entry's phrase is spoken (docs/dictionary.md, "When an entry plays"):
//   said     the phrase's words are spoken one after another, case and punctuation ignored
//            ("Enormous," says "enormous");
//   similar  a run of as many consecutive words of one spoken phrase (context_phrases) whose
//            MiniLM feature in that sentence — the mean of its words' words_in_context features,
//            normalised — has a cosine of at least the entry's threshold to the entry phrase's own
//            feature (its words in the phrase alone). Without MiniLM weights only `said` runs.
// One entry matches a run of words once: of matches of one entry whose runs share a word, the
// said one is kept, else the most similar. An entry whose threshold is 1 plays only where it is
// said; when every enabled entry's is, no feature is computed at all.
//
// Cost: MiniLM runs once over the speech's phrases (0.11 s for a minute of speech on 2 cores,
// `gesturegen bench --only dictionary`) and once per distinct entry phrase per PhraseFeatures
// (kept with the opened model, so a Blender session or a Python loop pays it once).
#include <map>
#include <string>
#include <vector>

#include "core/gesture_dictionary/gesture_dictionary.h"
#include "core/gesture_memory/spoken_words.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

// A phrase's words as matching compares them: split at word separators, each lower-cased
// (lower_case) with every punctuation code point (is_punctuation) removed; words left empty go.
std::vector<std::string> phrase_words(const std::string& text);

struct PhraseMatch {
  size_t entry = 0;       // index into the dictionary's entries
  size_t first_word = 0;  // index into the spoken words
  size_t word_count = 0;
  bool said = false;      // the words themselves (else a similar phrase)
  float similarity = 0;   // the cosine above (1 for a said phrase when no featuriser ran)
};

// The features similar phrases are judged by: the featuriser's words_in_context (MiniLM's, for
// similar phrases to mean anything; the hashed featuriser has no synonyms), with each entry
// phrase's own feature kept once computed. Not thread-safe: one caller at a time.
class PhraseFeatures {
 public:
  explicit PhraseFeatures(const TextFeaturiser& featuriser) : featuriser_(featuriser) {}
  const TextFeaturiser& featuriser() const { return featuriser_; }
  // The mean of the phrase's words' features, the phrase alone as their context, normalised.
  std::vector<TextFeature> of_phrases(const std::vector<std::vector<std::string>>& phrases);

 private:
  const TextFeaturiser& featuriser_;
  std::map<std::vector<std::string>, TextFeature> known_;
};

// Whether any enabled entry can play on a similar phrase (its threshold below 1).
bool looks_for_similar_phrases(const GestureDictionary& dictionary);

// Matches of every enabled entry, in spoken order (then entry order). `features` null, or no
// entry looking for similar phrases: said phrases only.
std::vector<PhraseMatch> match_phrases(const GestureDictionary& dictionary, const std::vector<SpokenWord>& words,
                                       PhraseFeatures* features);

}  // namespace gesturegen
