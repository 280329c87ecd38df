#pragma once
// Each word's feature alone: the featuriser applied to that one word (featurise({word})), the
// sentence embedding of a one-word sentence for MiniLM. Two readers want the same numbers for the
// same spoken words: the per-frame word features a model reads (core/runtime/word_features.h)
// and the gesture dictionary's similar phrases (core/gesture_dictionary/phrase_matching.h). A
// word's feature never changes, so it is computed once per featuriser for the whole process and
// both take it from here: generation with a dictionary pays MiniLM once per distinct word.
// The featuriser is known by its address, so it must live as long as the process
// (text_featuriser_for's do) or, in a test, answer every word as any featuriser later made at
// that address would (a test's featurisers with their own answers are `static`).
#include <string>
#include <vector>

#include "core/text/text_featuriser.h"

namespace gesturegen {

// One feature per word, in order; an empty word's is zeros (it is not featurised). Words not yet
// known go through the featuriser in one featurise_all call. Thread-safe.
std::vector<TextFeature> word_alone_features(const TextFeaturiser& featuriser, const std::vector<std::string>& words);

// featurise_all(segments), with the features alone of `words` made in the same featurise_all call
// and kept as word_alone_features keeps its own: one encoder pass where a caller needs both, as
// generation does for its units and its per-frame words. Each MiniLM pass streams every layer's
// weights (42 MB) again, which costs more than a short clip's few dozen tokens themselves.
// Words already known are not featurised again. Thread-safe.
std::vector<TextFeature> featurise_all_with_words_alone(const TextFeaturiser& featuriser,
                                                        const std::vector<std::vector<std::string>>& segments,
                                                        const std::vector<std::string>& words);

}  // namespace gesturegen
