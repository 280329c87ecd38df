#pragma once
// The Trimodal baseline (core/model/trimodal_baseline.h) for inference: the raw waveform through
// the strided convs, the word tokens through the embedding and the TCN, the speaker's style
// vector z = μ (eval mode: no sampling), per frame with the seed track into the bidirectional GRU
// decoder. A speaker outside 0 … speaker_count − 1 (−1 in generation) gets the average training
// speaker: the speakers' μ weighted by the speaker_frequency buffer (a plain mean while it is all
// zeros). Weights under the module's names (audio_encoder.{0,1,3,4,6,7,9}, word_embedding,
// text_encoder.{level}, text_features, speaker_embedding, speaker_mu, speaker_frequency, decoder,
// output.{0,2}).
#include <memory>

#include "core/model/model_config.h"
#include "core/runtime/baseline_networks.h"

namespace gesturegen::runtime {

// `weights` scoped to the baseline module ("baseline.").
std::unique_ptr<BaselineNetwork> read_trimodal_network(const ModelWeights& weights, const BaselineConfig& config);

}  // namespace gesturegen::runtime
