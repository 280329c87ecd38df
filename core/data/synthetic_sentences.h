#pragma once
// The synthetic corpus's sentences: our own vocabulary and templates (no outside text), every
// word tagged with the word class that decides its gesture (docs/synthetic_corpus.md).
#include <map>
#include <set>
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

// The held-out synonym words (docs/synthetic_corpus.md, "Synonyms"): every word of a gesturing
// class (self … question) → one word of like meaning that the corpus itself never says
// ("big" → "gigantic", "absolutely" → "utterly", "I" → "myself"). Content and function words
// have none.
const std::map<std::string, std::string>& gesture_word_synonyms();
// The sentence with each gesturing word replaced by its synonym; classes and ordinals stay, so
// the gestures it gets are the same.
SyntheticSentence with_synonyms(SyntheticSentence sentence);
// Every word a sentence of the original corpus can hold (the lists and the templates' words).
std::set<std::string> corpus_vocabulary();

}  // namespace gesturegen
