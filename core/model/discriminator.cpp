#include "core/model/discriminator.h"

#include "core/skeleton/ted10.h"
#include "core/model/synced_batch_norm.h"

namespace gesturegen {

namespace nn = torch::nn;

DiscriminatorImpl::DiscriminatorImpl(const DiscriminatorConfig& config) : input_(config.input) {
  const int64_t c = config.channels;
  const int64_t in = input_ == DiscriminatorInput::Motion ? 3 * ted10::kPoseDims : ted10::kPoseDims;
  auto leaky = [] { return nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2)); };
  features_ = register_module("features", nn::Sequential(
      nn::Conv1d(nn::Conv1dOptions(in, c, 3).padding(1)), leaky(),
      nn::Conv1d(nn::Conv1dOptions(c, 2 * c, 4).stride(2).padding(1)), SyncedBatchNorm1d(2 * c), leaky(),
      nn::Conv1d(nn::Conv1dOptions(2 * c, 2 * c, 3).padding(1)), SyncedBatchNorm1d(2 * c), leaky()));
  head_ = register_module("head", nn::Linear(2 * c, 1));
}

torch::Tensor DiscriminatorImpl::forward(const torch::Tensor& poses) {
  const int64_t frames = poses.size(1);
  auto velocity = poses.narrow(1, 1, frames - 1) - poses.narrow(1, 0, frames - 1);
  torch::Tensor input = velocity;
  if (input_ == DiscriminatorInput::Motion) {
    // Per frame 1 … l−1: the pose, its velocity, its acceleration (0 at the first).
    auto acceleration = torch::cat({torch::zeros_like(velocity.narrow(1, 0, 1)),
                                    velocity.narrow(1, 1, frames - 2) - velocity.narrow(1, 0, frames - 2)}, 1);
    input = torch::cat({poses.narrow(1, 1, frames - 1), velocity, acceleration}, 2);
  }
  auto features = features_->forward(input.transpose(1, 2)).mean(2);
  return head_->forward(features).squeeze(1);
}

}  // namespace gesturegen
