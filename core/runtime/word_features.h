#pragma once
// Per-frame word features (generator.word_feature_dims > 0, docs/model.md "When the words are
// spoken"): for every frame of a segment, the model's own text featuriser's feature of the ONE
// word spoken at that frame (the featuriser applied to that word alone), zeros at pad frames.
// The segment's dictionary query says WHICH gestures its words call for; these say WHEN each
// word is spoken, which a single 34-frame query cannot. With MiniLM, a word the corpus never
// said gets a feature near its synonyms'; with the hashed featuriser it gets an unrelated one.
// Frames are 15 fps pose frames. Torch-free: the runtime and the trainer share it.
#include <memory>
#include <string>
#include <vector>

#include "core/model/model_config.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

// Retrieval of a known word by meaning (generator.word_retrieval_similarity, docs/model.md
// "Words the model never heard"): a word outside `vocabulary` takes the feature of the
// vocabulary word whose feature is most similar to its own (cosine; the first in vocabulary
// order on a tie), when that cosine is at least `min_similarity`; otherwise it keeps its own.
// An empty vocabulary or min_similarity 0 turns it off.
// `vocabulary_features`, when given, are the vocabulary's own features in vocabulary order as the
// trainer recorded them in the model file (inference.word_vocabulary_features): MiniLM over 158
// words costs 0.13 s on two cores, more than the rest of a short generation. Without them the
// vocabulary is featurised once per process, when the first word outside it comes.
struct WordRetrieval {
  std::vector<std::string> vocabulary;
  double min_similarity = 0.0;
  std::shared_ptr<const std::vector<TextFeature>> vocabulary_features;
  bool enabled() const { return !vocabulary.empty() && min_similarity > 0.0; }
};
WordRetrieval word_retrieval_of(const ModelConfig& config);

// Each vocabulary word's feature alone, in vocabulary order: what the trainer records for
// word_retrieval_of(config) so that generation need not featurise the vocabulary.
std::vector<TextFeature> word_vocabulary_features(const TextFeaturiser& featuriser, const WordRetrieval& retrieval);

// B × T × 384 floats, row-major (as the runtime's 384 × (B · T) sequences lie in memory):
// row [b][t] = featuriser.featurise({frame_words[b][t]}) (zeros for a pad, kPadToken or ""), or, with `retrieval` enabled and a word outside its vocabulary, the
// feature of the vocabulary word it retrieves. Every distinct word is featurised, and its
// retrieval decided, once per process, featuriser and retrieval rule: the featuriser is known
// by its address, so it must live as long as the process (text_featuriser_for's do) or, in a
// test, answer every word as any featuriser later made at that address would.
std::vector<float> frame_word_feature_values(const TextFeaturiser& featuriser,
                                             const std::vector<std::vector<std::string>>& frame_words,
                                             const WordRetrieval& retrieval = {});

// The distinct words of `frame_words` whose own feature frame_word_feature_values takes from the
// featuriser (word_alone_features.h): all but the pads and, where the model file records the
// vocabulary's features, the vocabulary words. Sorted. A caller that featurises them in its own
// pass beforehand (featurise_all_with_words_alone) saves frame_word_feature_values a pass.
std::vector<std::string> words_featurised_alone(const std::vector<std::vector<std::string>>& frame_words,
                                                const WordRetrieval& retrieval = {});

}  // namespace gesturegen
