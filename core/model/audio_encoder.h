#pragma once
// The audio encoder E_a (DESIGN §5, paper §3.4, Fig. 4): a segment's log-Mel spectrogram
// (B × 128 mels × 70 frames, dB ≤ 0 as the dataset stores it) → per-pose-frame audio features
// U (B × 34 × audio_feature_dims). Three backbones behind one interface:
//   UNet  — FC pre-extractor of ConvNorm (conv + BatchNorm + LeakyReLU 0.2) over the mels,
//           resampled to the 34 pose frames, then a 1-D UNet over time whose expansive path
//           concatenates the contracting path's features (skip connections).
//   AST   — patch embedding (a conv over 128-mel × 4-frame patches at a 2-frame stride gives
//           exactly 34 time tokens, one per pose frame), learned positional embeddings, a
//           transformer encoder, a linear head.
//   Mixed — the UNet of a further simplified config with a transformer (linear layer in,
//           linear layer out) between the last contracting and the first expansive layer.
// The spectrogram is scaled as dB / 40 + 1 (−80…0 dB → −1…1) inside the encoder.
#include <memory>

#include <torch/torch.h>

#include "core/model/model_config.h"
#include "core/model/synced_batch_norm.h"

namespace gesturegen {

class AudioEncoderImpl : public torch::nn::Module {
 public:
  virtual torch::Tensor forward(const torch::Tensor& log_mel) = 0;
};

// conv (kernel 3, padding 1, optional stride) + BatchNorm1d + LeakyReLU(0.2).
class ConvNormImpl : public torch::nn::Module {
 public:
  ConvNormImpl(int64_t in, int64_t out, int64_t stride = 1);
  torch::Tensor forward(const torch::Tensor& x);
 private:
  torch::nn::Conv1d conv_{nullptr};
  SyncedBatchNorm1d norm_{nullptr};
};
TORCH_MODULE(ConvNorm);

std::shared_ptr<AudioEncoderImpl> make_audio_encoder(const GeneratorConfig& config);

// dB / 40 + 1: the log-Mel as every encoder of it reads it (−80…0 dB → −1…1).
torch::Tensor scale_log_mel(const torch::Tensor& log_mel_db);

int64_t parameter_count(const torch::nn::Module& module);

}  // namespace gesturegen
