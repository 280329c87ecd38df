#pragma once
// Where a dictionary entry's phrase is spoken (docs/dictionary.md, "When an entry plays"):
//   said     the phrase's words are spoken one after another, case and punctuation ignored
//            ("Enormous," says "enormous");
//   similar  a run of as many consecutive words of one spoken phrase (context_phrases) each of
//            whose words has a cosine of at least the entry's threshold to the entry phrase's word
//            at that place, both words' MiniLM features taken alone
//            (core/text/word_alone_features.h); the run's similarity is its least cosine. Each
//            word alone, not in its sentence: measured, the word alone keeps synonyms above
//            antonyms where the sentence blurs them; and word by word, so that a phrase sharing
//            one word with the entry ("of the", "of course") is not taken for it
//            (docs/dictionary.md). Without MiniLM weights only `said` runs.
// One entry matches a run of words once: of matches of one entry whose runs share a word, the
// said one is kept, else the most similar. An entry whose threshold is 1 plays only where it is
// said; when every enabled entry's is, no feature is computed at all.
//
// Cost: MiniLM runs once per distinct word, spoken or in an entry phrase, per process; a model
// with per-frame word features has already featurised every spoken word the same way.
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
  float similarity = 0;   // the least cosine above (1 for a said phrase when no featuriser ran)
};

// Whether any enabled entry can play on a similar phrase (its threshold below 1).
bool looks_for_similar_phrases(const GestureDictionary& dictionary);

// Matches of every enabled entry, in spoken order (then entry order). `featuriser`: the one
// similar phrases are judged by (MiniLM's, for similar phrases to mean anything; the hashed
// featuriser has no synonyms), living as long as the process (word_alone_features keeps its
// answers by its address); null, or no entry looking for similar phrases: said phrases only.
std::vector<PhraseMatch> match_phrases(const GestureDictionary& dictionary, const std::vector<SpokenWord>& words,
                                       const TextFeaturiser* featuriser);

}  // namespace gesturegen
