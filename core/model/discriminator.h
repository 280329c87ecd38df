#pragma once
// The CNN discriminator D (DESIGN §5): like the TED reference it sees frame differences of a
// pose segment (B × 34 × 27 mean-subtracted dir-vecs → B × 33 × 27 velocities) and returns one
// logit per segment (D(y) = sigmoid(logit) = probability "real").
#include <torch/torch.h>

#include "core/model/model_config.h"

namespace gesturegen {

class DiscriminatorImpl : public torch::nn::Module {
 public:
  explicit DiscriminatorImpl(const DiscriminatorConfig& config);
  torch::Tensor forward(const torch::Tensor& poses);  // → B logits
 private:
  torch::nn::Sequential features_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(Discriminator);

}  // namespace gesturegen
