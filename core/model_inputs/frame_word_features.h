#pragma once
// Per-frame word features as a tensor for the libtorch networks (core/runtime/word_features.h
// has the rule and the torch-free table both sides read).
#include <string>
#include <vector>

#include <torch/torch.h>

#include "core/model/model_config.h"
#include "core/model/segment_inputs.h"
#include "core/runtime/word_features.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

// B × T × 384 float: frame_word_feature_values as a tensor.
torch::Tensor frame_word_features(const TextFeaturiser& featuriser,
                                  const std::vector<std::vector<std::string>>& frame_words,
                                  const WordRetrieval& retrieval = {});

// Sets inputs.word_features from frame_words when `config` reads them (word_feature_dims > 0),
// with the featuriser of config.text_features and the config's word retrieval; does nothing otherwise. Throws InputError (naming
// `who`) for a MiniLM model without MiniLM weights (text_featuriser_choice.h).
void attach_word_features(SegmentInputs& inputs, const std::vector<std::vector<std::string>>& frame_words,
                          const ModelConfig& config, const std::string& who);

}  // namespace gesturegen
