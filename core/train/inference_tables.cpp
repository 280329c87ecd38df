#include "core/train/inference_tables.h"

#include "core/model_files/checkpoint_metadata.h"
#include "core/model_inputs/text_featuriser_choice.h"
#include "core/runtime/word_features.h"

namespace gesturegen {

std::map<std::string, torch::Tensor> inference_tables(const ModelConfig& config) {
  const WordRetrieval retrieval = word_retrieval_of(config);
  if (config.generator.word_feature_dims == 0 || !retrieval.enabled()) return {};
  const auto featuriser = text_featuriser_for(config.text_features, "config " + config.name);
  const std::vector<TextFeature> features = word_vocabulary_features(*featuriser, retrieval);
  torch::Tensor table = torch::empty({int64_t(features.size()), kTextFeatureDims}, torch::kFloat32);
  for (size_t w = 0; w < features.size(); ++w)
    std::copy(features[w].begin(), features[w].end(), table[int64_t(w)].data_ptr<float>());
  return {{std::string(kInferenceTensorPrefix) + "word_vocabulary_features", table}};
}

}  // namespace gesturegen
