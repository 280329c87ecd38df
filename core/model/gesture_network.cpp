#include "core/model/gesture_network.h"

#include "core/text/text_featuriser.h"

namespace gesturegen {

GestureNetworkImpl::GestureNetworkImpl(const ModelConfig& config) : config_(config) {
  // Weight initialisation is drawn from the training seed, so one config gives one start.
  torch::manual_seed(config.training.seed);
  pose_autoencoder_ = register_module("pose_autoencoder", PoseAutoencoder(config.pose_autoencoder));
  const int64_t latent = config.pose_autoencoder.latent_dims;
  if (config.family != ModelFamily::MemoryGan) {
    baseline_ = register_module("baseline", make_baseline(config));
    if (baseline_->uses_discriminator())
      discriminator_ = register_module("discriminator", Discriminator(config.discriminator));
    return;
  }
  if (config.dictionary.enabled)
    dictionary_ = register_module("dictionary", DictionaryNetwork(config.dictionary, kTextFeatureDims, latent));
  generator_ = register_module("generator", PoseGenerator(config.generator, config.dictionary.enabled ? latent : 0));
  discriminator_ = register_module("discriminator", Discriminator(config.discriminator));
}

std::vector<torch::Tensor> GestureNetworkImpl::generator_parameters() {
  if (baseline_) return baseline_->parameters();
  std::vector<torch::Tensor> params = generator_->parameters();
  if (dictionary_)
    for (auto& p : dictionary_->query_encoder()->parameters()) params.push_back(p);
  return params;
}

GeneratedSegments GestureNetworkImpl::generate(const SegmentInputs& inputs) {
  GeneratedSegments out;
  if (baseline_) {
    out.poses = baseline_->forward(inputs);
    return out;
  }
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
  counts["family"] = to_string(config_.family);
  counts["pose_autoencoder"] = parameter_count(*self->pose_autoencoder_);
  counts["discriminator"] = discriminator_ ? parameter_count(*self->discriminator_) : 0;
  if (baseline_) {
    for (const char* part : {"audio_encoder", "seed_encoder", "decoder", "query_encoder", "memory_floats"}) counts[part] = 0;
    counts["generator_total"] = parameter_count(*self->baseline_);
    counts["baseline"] = self->baseline_->part_counts();
    return counts;
  }
  counts["audio_encoder"] = parameter_count(*self->generator_->audio_encoder());
  counts["seed_encoder"] = parameter_count(*self->generator_->seed_encoder());
  counts["decoder"] = parameter_count(*self->generator_->decoder());
  counts["generator_total"] = parameter_count(*self->generator_);
  counts["query_encoder"] = dictionary_ ? parameter_count(*self->dictionary_->query_encoder()) : 0;
  counts["memory_floats"] = dictionary_ ? self->dictionary_->keys().numel() + self->dictionary_->values().numel() : 0;
  return counts;
}

}  // namespace gesturegen
