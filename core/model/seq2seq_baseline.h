#pragma once
// The Seq2Seq baseline (text → gesture; Yoon et al. 2019 as the TED reference trains it):
//   encoder  the 34 per-frame word tokens (SegmentInputs.word_tokens; a word repeats over the
//            frames it is spoken in, pads in silence) → a learned embedding (ours, where the
//            reference used 300-d fastText) → bidirectional GRU; the two directions are summed.
//   decoder  an attention GRU that emits the 34 frames one by one. Its input at frame t is
//            the seed frame t where a seed is given (t < l_seed), else its own output at t − 1
//            (zeros at t = 0), plus a seed flag; additive (Bahdanau) attention of its top
//            hidden state over the encoder outputs gives the context it reads beside the input.
//            Its initial hidden state is the encoder's final state, both directions summed.
//   loss     regression_weight · MSE + continuity_weight · mean |ŷ_t − ŷ_{t−1}|
//            + variance_weight · variance, variance = −Σ_{b,d} ‖ŷ_{b,·,d}‖₂ / (B·34·27)
//            (rewards motion away from the mean pose, which MSE alone pulls towards).
// Sizes from config.baseline: word_embedding_dims, hidden, layers, dropout.
#include "core/model/baseline.h"

namespace gesturegen {

class Seq2SeqBaselineImpl : public BaselineImpl {
 public:
  explicit Seq2SeqBaselineImpl(const ModelConfig& config);
  torch::Tensor forward(const SegmentInputs& inputs) override;
  BaselineTrainingStep training_step(const SegmentInputs& inputs, const torch::Tensor& target) override;
  nlohmann::json part_counts() override;

 private:
  BaselineConfig config_;
  torch::nn::Embedding words_{nullptr};
  torch::nn::GRU encoder_{nullptr};
  torch::nn::Linear pose_input_{nullptr};
  torch::nn::Linear attention_query_{nullptr}, attention_keys_{nullptr}, attention_score_{nullptr};
  torch::nn::GRU decoder_{nullptr};
  torch::nn::Linear output_{nullptr};
};

}  // namespace gesturegen
