#include "core/model_inputs/frame_word_features.h"

#include <cstring>

#include "core/model_inputs/text_featuriser_choice.h"

namespace gesturegen {

torch::Tensor frame_word_features(const TextFeaturiser& featuriser,
                                  const std::vector<std::vector<std::string>>& frame_words,
                                  const WordRetrieval& retrieval) {
  const int64_t batch = int64_t(frame_words.size());
  const int64_t frames = batch ? int64_t(frame_words[0].size()) : 0;
  const std::vector<float> values = frame_word_feature_values(featuriser, frame_words, retrieval);
  torch::Tensor out = torch::empty({batch, frames, kTextFeatureDims});
  std::memcpy(out.data_ptr<float>(), values.data(), values.size() * sizeof(float));
  return out;
}

void attach_word_features(SegmentInputs& inputs, const std::vector<std::vector<std::string>>& frame_words,
                          const ModelConfig& config, const std::string& who) {
  if (config.generator.word_feature_dims <= 0) return;
  const auto featuriser = text_featuriser_for(config.text_features, who);
  inputs.word_features = frame_word_features(*featuriser, frame_words, word_retrieval_of(config));
}

}  // namespace gesturegen
