#pragma once
// The CNN discriminator D (DESIGN §5): like the TED reference it sees frame differences of a
// pose segment (B × 34 × 27 mean-subtracted dir-vecs → B × 33 × 27 velocities) and returns one
// logit per segment (D(y) = sigmoid(logit) = probability "real"). With input "motion" it sees
// per frame the pose, its velocity and its acceleration (B × 33 × 81).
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
  DiscriminatorInput input_;
};
TORCH_MODULE(Discriminator);

}  // namespace gesturegen
