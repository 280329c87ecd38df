#pragma once
// The Seq2Seq baseline (core/model/seq2seq_baseline.h) for inference: the word tokens through
// the embedding and the bidirectional GRU encoder, then the attention GRU decoder frame by frame,
// teacher-forced by the seed where one is given. Weights under the module's names
// (word_embedding, encoder, pose_input, attention_query, attention_keys, attention_score,
// decoder, output).
#include <memory>

#include "core/model/model_config.h"
#include "core/runtime/baseline_networks.h"

namespace gesturegen::runtime {

// `weights` scoped to the baseline module ("baseline.").
std::unique_ptr<BaselineNetwork> read_seq2seq_network(const ModelWeights& weights, const BaselineConfig& config);

}  // namespace gesturegen::runtime
