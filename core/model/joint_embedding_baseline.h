#pragma once
// The JointEmbedding baseline (Ahuja & Morency 2019 as the TED reference adapts it): a speech
// encoder and a pose encoder map into one shared embedding_dims-d space, and one GRU decoder
// turns an embedding (plus the seed) into 34 frames.
//   speech encoder  log-Mel (B × 128 × 70, scaled dB/40 + 1 as the audio encoders do) → 4
//                   ConvNorm layers (70 → 35 → 18 → 9 frames) → flatten → linear → z_s
//   pose encoder    target poses (B × 34 × 27) → 3 ConvNorm layers (34 → 17 → 9) → flatten
//                   → linear → z_p
//   decoder         per frame [z, seed track (seed pose + flag, baseline.h)] → bidirectional
//                   GRU (directions summed) → linear → 27
//   training        regression_weight · (L1(decode(z_s), y) + L1(decode(z_p), y))
//                   + embedding_weight · mean (z_s − z_p)²
//   generation      the speech path: decode(z_s). The pose path is used only in training.
// Sizes from config.baseline: hidden (encoder channels and GRU width), layers, dropout,
// embedding_dims.
#include "core/model/baseline.h"

namespace gesturegen {

class JointEmbeddingBaselineImpl : public BaselineImpl {
 public:
  explicit JointEmbeddingBaselineImpl(const ModelConfig& config);
  torch::Tensor forward(const SegmentInputs& inputs) override;
  BaselineTrainingStep training_step(const SegmentInputs& inputs, const torch::Tensor& target) override;
  nlohmann::json part_counts() override;

  torch::Tensor encode_speech(const torch::Tensor& log_mel);  // B × embedding_dims
  torch::Tensor encode_poses(const torch::Tensor& poses);     // B × embedding_dims
  torch::Tensor decode(const torch::Tensor& embedding, const SegmentInputs& inputs);  // B × 34 × 27

 private:
  BaselineConfig config_;
  torch::nn::Sequential speech_conv_{nullptr}, pose_conv_{nullptr};
  torch::nn::Linear speech_out_{nullptr}, pose_out_{nullptr};
  torch::nn::GRU decoder_{nullptr};
  torch::nn::Linear output_{nullptr};
};

}  // namespace gesturegen
