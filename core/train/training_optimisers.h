#pragma once
// The Adam optimisers of a training run, β = (training.beta1, training.beta2): one for the pose
// autoencoder (pose-ae stage), one for the generator and, for a family with a discriminator, one
// for the discriminator (gan stage); and their moments as checkpoint tensors, for --resume.
#include <map>
#include <optional>
#include <string>

#include <torch/torch.h>

#include "core/model/gesture_network.h"

namespace gesturegen {

struct TrainingOptimisers {
  // After the network is on its device (Module::to keeps each parameter's identity).
  TrainingOptimisers(GestureNetwork& network, const TrainingConfig& t);

  // Under "training.adam.pose_ae.", ".generator." and ".discriminator." (adam_state.h).
  void put(std::map<std::string, torch::Tensor>& tensors);
  void take(const std::map<std::string, torch::Tensor>& tensors);

  torch::optim::Adam pose_autoencoder;
  torch::optim::Adam generator;
  std::optional<torch::optim::Adam> discriminator;
};

}  // namespace gesturegen
