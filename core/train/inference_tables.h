#pragma once
// The tables a model file carries for generation alone (checkpoint_metadata.h's
// kInferenceTensorPrefix), computed from the trained config when the inference model is written.
#include <map>
#include <string>

#include <torch/torch.h>

#include "core/model/model_config.h"

namespace gesturegen {

// inference.word_vocabulary_features (vocabulary words × 384) for a config with word retrieval:
// each vocabulary word's feature alone by the config's text featuriser, in vocabulary order, so
// that generation retrieves without featurising the vocabulary (core/runtime/word_features.h).
// Empty for any other config.
std::map<std::string, torch::Tensor> inference_tables(const ModelConfig& config);

}  // namespace gesturegen
