#pragma once
// The Trimodal baseline (Yoon et al. 2020, "Speech gesture generation from the trimodal
// context", as its public reference builds it):
//   audio    the raw 16 kHz waveform of the segment (SegmentInputs.audio, 36,267 samples,
//            zero-padded by 1,600 on each side) → 4 strided 1-D convs (kernel 15, strides
//            5, 6, 6, 6; BatchNorm + LeakyReLU between) → exactly 34 frames × embedding_dims
//   text     the 34 per-frame word tokens → learned embedding (word_embedding_dims) → a TCN of
//            text_levels residual blocks of text_channels (dilation 2^level, kernel
//            text_kernel, centred padding so the 34 frames are kept) → linear → embedding_dims
//   speaker  an embedding of the dataset's speaker index (speaker_count × speaker_embedding_dims)
//            → linear layers to μ and log σ²; training samples z = μ + σ·ε (reparameterised),
//            eval uses z = μ. An unknown speaker (index −1, as generation passes, or any index
//            outside 0 … speaker_count − 1) gets the mean of the speakers' μ weighted by how
//            many training samples each had (the buffer speaker_frequency, kept in the
//            checkpoint): one deterministic "average training speaker". Speakers the training
//            data never had keep their random initial embedding, so they must not count.
//   decoder  per frame [seed pose, seed flag (seed track, baseline.h), audio, text, z] →
//            bidirectional GRU (hidden, layers, dropout; directions summed) → linear → hidden/2
//            → LeakyReLU → linear → 27
//   loss     regression_weight · Huber(ŷ, y) + kl_weight · KL(N(μ, σ²) ‖ N(0, 1)), plus the
//            trainer's adversarial term (the shared discriminator) from
//            training.adversarial_start_epoch.
#include "core/model/baseline.h"

namespace gesturegen {

class TrimodalBaselineImpl : public BaselineImpl {
 public:
  explicit TrimodalBaselineImpl(const ModelConfig& config);
  torch::Tensor forward(const SegmentInputs& inputs) override;
  BaselineTrainingStep training_step(const SegmentInputs& inputs, const torch::Tensor& target) override;
  bool uses_discriminator() const override { return true; }
  nlohmann::json part_counts() override;

  torch::Tensor encode_audio(const torch::Tensor& audio);         // B × samples → B × 34 × E
  torch::Tensor encode_text(const torch::Tensor& word_tokens);    // B × 34 → B × 34 × E

 private:
  struct Speaker {
    torch::Tensor z, mu, log_variance;  // B × S; mu/log_variance only over known speakers
  };
  Speaker encode_speaker(const torch::Tensor& speaker, bool sample);
  torch::Tensor decode(const SegmentInputs& inputs, const torch::Tensor& speaker_z);

  BaselineConfig config_;
  torch::nn::Sequential audio_encoder_{nullptr};
  torch::nn::Embedding words_{nullptr};
  torch::nn::Sequential text_encoder_{nullptr};
  torch::nn::Linear text_out_{nullptr};
  torch::nn::Embedding speakers_{nullptr};
  torch::nn::Linear speaker_mu_{nullptr}, speaker_log_variance_{nullptr};
  torch::Tensor speaker_frequency_;  // speaker_count floats: training samples seen per speaker
  torch::nn::GRU decoder_{nullptr};
  torch::nn::Sequential output_{nullptr};
};

}  // namespace gesturegen
