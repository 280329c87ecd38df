#pragma once
// The pose feature extractor (DESIGN §5, the TED reference's unsupervised conv autoencoder):
// a 34-frame segment of mean-subtracted ted10 dir-vecs (dataset frame, B × 34 × 27) ↔ a
// latent of latent_dims (32). Its encoder gives the dictionary's values and FGD's space, so it
// is trained first (L1 + velocity L1) and frozen afterwards.
#include <torch/torch.h>

#include "core/model/model_config.h"

namespace gesturegen {

class PoseAutoencoderImpl : public torch::nn::Module {
 public:
  explicit PoseAutoencoderImpl(const PoseAutoencoderConfig& config);
  torch::Tensor encode(const torch::Tensor& poses);   // B × 34 × 27 → B × latent
  torch::Tensor decode(const torch::Tensor& latent);  // B × latent → B × 34 × 27
  torch::Tensor forward(const torch::Tensor& poses) { return decode(encode(poses)); }

  // L1 + velocity_weight × L1 of frame differences, both means over elements.
  static torch::Tensor reconstruction_loss(const torch::Tensor& reconstructed, const torch::Tensor& target,
                                           double velocity_weight);

 private:
  torch::nn::Sequential encoder_conv_{nullptr}, encoder_fc_{nullptr};
  torch::nn::Sequential decoder_fc_{nullptr}, decoder_conv_{nullptr};
};
TORCH_MODULE(PoseAutoencoder);

}  // namespace gesturegen
