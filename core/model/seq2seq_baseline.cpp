#include "core/model/seq2seq_baseline.h"

#include "core/data/dataset.h"
#include "core/model/audio_encoder.h"
#include "core/model/batch_dropout_layers.h"
#include "core/skeleton/ted10.h"
#include "core/text/word_token.h"

namespace gesturegen {

namespace nn = torch::nn;

Seq2SeqBaselineImpl::Seq2SeqBaselineImpl(const ModelConfig& config) : config_(config.baseline) {
  const auto& c = config_;
  words_ = register_module("word_embedding", nn::Embedding(kWordTokenCount, c.word_embedding_dims));
  encoder_ = register_module("encoder", nn::GRU(gru_options(c.word_embedding_dims, c.hidden, c.layers, c.dropout, true)));
  pose_input_ = register_module("pose_input", nn::Linear(ted10::kPoseDims + 1, c.hidden));
  attention_query_ = register_module("attention_query", nn::Linear(c.hidden, c.hidden));
  attention_keys_ = register_module("attention_keys", nn::Linear(nn::LinearOptions(c.hidden, c.hidden).bias(false)));
  attention_score_ = register_module("attention_score", nn::Linear(nn::LinearOptions(c.hidden, 1).bias(false)));
  decoder_ = register_module("decoder", nn::GRU(gru_options(2 * c.hidden, c.hidden, c.layers, c.dropout, false)));
  output_ = register_module("output", nn::Linear(c.hidden, ted10::kPoseDims));
}

torch::Tensor Seq2SeqBaselineImpl::forward(const SegmentInputs& inputs) {
  const int64_t batch = inputs.word_tokens.size(0), hidden = config_.hidden, layers = config_.layers;
  auto [encoded, encoder_state] = gru_with_batch_dropout(encoder_, words_->forward(inputs.word_tokens));
  encoded = sum_directions(encoded, hidden);                                  // B × 34 × H
  auto keys = attention_keys_->forward(encoded);                              // computed once
  // h_n is (layers · 2) × B × H, layer-major: sum each layer's forward and backward state.
  auto state = encoder_state.view({layers, 2, batch, hidden}).sum(1).contiguous();

  const int64_t seed_frames = inputs.seed.size(1);
  auto mask = inputs.seed_mask.reshape({batch, 1}).to(inputs.seed.dtype());
  auto previous = torch::zeros({batch, ted10::kPoseDims}, inputs.seed.options());
  std::vector<torch::Tensor> frames;
  for (int64_t t = 0; t < kSegmentFrames; ++t) {
    torch::Tensor pose_in = previous, flag = torch::zeros({batch, 1}, inputs.seed.options());
    if (t < seed_frames) {  // teacher-forced by the seed where one is given
      pose_in = mask * inputs.seed.select(1, t) + (1 - mask) * previous;
      flag = mask;
    }
    auto x = torch::relu(pose_input_->forward(torch::cat({pose_in, flag}, 1)));  // B × H
    auto query = attention_query_->forward(state[layers - 1]).unsqueeze(1);      // B × 1 × H
    auto weights = torch::softmax(attention_score_->forward(torch::tanh(keys + query)), 1);  // B × 34 × 1
    auto context = (weights * encoded).sum(1);                                    // B × H
    auto [out, next_state] = gru_with_batch_dropout(decoder_, torch::cat({x, context}, 1).unsqueeze(1), state);
    state = next_state;
    previous = output_->forward(out.squeeze(1));
    frames.push_back(previous);
  }
  return torch::stack(frames, 1);
}

BaselineTrainingStep Seq2SeqBaselineImpl::training_step(const SegmentInputs& inputs, const torch::Tensor& target) {
  BaselineTrainingStep step;
  step.poses = forward(inputs);
  const auto& y = step.poses;
  auto continuity = (y.narrow(1, 1, kSegmentFrames - 1) - y.narrow(1, 0, kSegmentFrames - 1)).abs().mean();
  auto variance = -y.norm(2, {1}).sum() / double(y.numel());
  step.losses = {{"mse", torch::mse_loss(y, target), config_.regression_weight},
                 {"continuity", continuity, config_.continuity_weight},
                 {"variance", variance, config_.variance_weight}};
  return step;
}

nlohmann::json Seq2SeqBaselineImpl::part_counts() {
  int64_t decoder = 0;
  for (nn::Module* m : std::initializer_list<nn::Module*>{pose_input_.get(), attention_query_.get(), attention_keys_.get(),
                                                          attention_score_.get(), decoder_.get(), output_.get()})
    decoder += parameter_count(*m);
  return {{"word_embedding", parameter_count(*words_)}, {"encoder", parameter_count(*encoder_)}, {"decoder", decoder}};
}

}  // namespace gesturegen
