#pragma once
// The JointEmbedding baseline (core/model/joint_embedding_baseline.h) for inference: its speech
// path, the one generation takes. The log-Mel through the four ConvNorm layers and the linear
// layer to the shared embedding, which with the seed track drives the bidirectional GRU decoder.
// The pose encoder (training only) is not read. Weights under the module's names
// (speech_encoder, speech_embedding, decoder, output).
#include <memory>

#include "core/model/model_config.h"
#include "core/runtime/baseline_networks.h"

namespace gesturegen::runtime {

// `weights` scoped to the baseline module ("baseline.").
std::unique_ptr<BaselineNetwork> read_joint_embedding_network(const ModelWeights& weights, const BaselineConfig& config);

}  // namespace gesturegen::runtime
