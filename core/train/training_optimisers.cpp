#include "core/train/training_optimisers.h"

#include "core/train/adam_state.h"

namespace gesturegen {

namespace {
torch::optim::AdamOptions adam(double learning_rate, const TrainingConfig& t) {
  return torch::optim::AdamOptions(learning_rate).betas(std::make_tuple(t.beta1, t.beta2));
}
}  // namespace

TrainingOptimisers::TrainingOptimisers(GestureNetwork& network, const TrainingConfig& t)
    : pose_autoencoder(network->pose_autoencoder()->parameters(), adam(t.pose_ae_learning_rate, t)),
      generator(network->generator_parameters(), adam(t.generator_learning_rate, t)) {
  if (network->discriminator())
    discriminator.emplace(network->discriminator()->parameters(), adam(t.discriminator_learning_rate, t));
}

void TrainingOptimisers::put(std::map<std::string, torch::Tensor>& tensors) {
  put_adam(tensors, pose_autoencoder, "training.adam.pose_ae.");
  put_adam(tensors, generator, "training.adam.generator.");
  if (discriminator) put_adam(tensors, *discriminator, "training.adam.discriminator.");
}

void TrainingOptimisers::take(const std::map<std::string, torch::Tensor>& tensors) {
  take_adam(tensors, pose_autoencoder, "training.adam.pose_ae.");
  take_adam(tensors, generator, "training.adam.generator.");
  if (discriminator) take_adam(tensors, *discriminator, "training.adam.discriminator.");
}

}  // namespace gesturegen
