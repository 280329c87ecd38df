#pragma once
// The synthetic corpus's sentences: our own vocabulary and templates (no outside text), every
// word tagged with the word class that decides its gesture (docs/synthetic_corpus.md).
#include <string>
#include <vector>

#include "core/data/synthetic_random.h"

namespace gesturegen {

enum class WordClass {
  Function,     // articles, prepositions, auxiliaries: no gesture of their own
  Content,      // nouns, verbs, adjectives: beat gestures when stressed
  Self,         // I, me, my, we: hand to chest
  Addressee,    // you, your: open palm forward
  Deixis,       // this, that, here, there: pointing
  SizeBig,      // big, huge, wide, everything: hands apart
  SizeSmall,    // small, tiny, little: hands together
  Negation,     // no, not, never, nothing: sideways wave
  Enumeration,  // first, second, third, next: counting positions
  Emphasis,     // really, very, absolutely: two-handed downward stroke
  Question,     // what, why, how, where: palms up
};
constexpr int kWordClassCount = 11;

const char* word_class_name(WordClass word_class);

struct SyntheticWord {
  std::string text;  // lower case, no punctuation (what the voice reports back)
  WordClass word_class;
  int ordinal = 0;   // for Enumeration: 1, 2, 3 … (the counting position)
};

struct SyntheticSentence {
  std::vector<SyntheticWord> words;
  bool question = false;
  std::string text() const;  // words joined, first letter upper case, ending in "." or "?"
};

SyntheticSentence generate_sentence(SyntheticRandom& random);

}  // namespace gesturegen
