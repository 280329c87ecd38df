#include "core/model/gesture_network.h"

#include "core/text/text_featuriser.h"

namespace gesturegen {

GestureNetworkImpl::GestureNetworkImpl(const ModelConfig& config) : config_(config) {
  // Weight initialisation is drawn from the training seed, so one config gives one start.
  torch::manual_seed(config.training.seed);
  pose_autoencoder_ = register_module("pose_autoencoder", PoseAutoencoder(config.pose_autoencoder));
  const int64_t latent = config.pose_autoencoder.latent_dims;
  if (config.dictionary.enabled)
    dictionary_ = register_module("dictionary", DictionaryNetwork(config.dictionary, kTextFeatureDims, latent));
  generator_ = register_module("generator", PoseGenerator(config.generator, config.dictionary.enabled ? latent : 0));
  discriminator_ = register_module("discriminator", Discriminator(config.discriminator));
}

GeneratedSegments GestureNetworkImpl::generate(const SegmentInputs& inputs) {
  GeneratedSegments out;
  torch::Tensor value;
  if (dictionary_) {
    out.lookup = dictionary_->lookup(inputs.text_feature);
    value = out.lookup->value;
  }
  out.poses = generator_->forward(inputs.log_mel, inputs.seed, inputs.seed_mask, value);
  return out;
}

nlohmann::json GestureNetworkImpl::parameter_counts() const {
  auto* self = const_cast<GestureNetworkImpl*>(this);
  nlohmann::json counts;
  counts["audio_encoder"] = parameter_count(*self->generator_->audio_encoder());
  counts["seed_encoder"] = parameter_count(*self->generator_->seed_encoder());
  counts["decoder"] = parameter_count(*self->generator_->decoder());
  counts["generator_total"] = parameter_count(*self->generator_);
  counts["query_encoder"] = dictionary_ ? parameter_count(*self->dictionary_->query_encoder()) : 0;
  counts["memory_floats"] = dictionary_ ? self->dictionary_->keys().numel() + self->dictionary_->values().numel() : 0;
  counts["pose_autoencoder"] = parameter_count(*self->pose_autoencoder_);
  counts["discriminator"] = parameter_count(*self->discriminator_);
  return counts;
}

}  // namespace gesturegen
