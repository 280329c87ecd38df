#include "core/model/gesture_network.h"

#include "core/model/compute_device.h"
#include "core/model/retrieval_alignment.h"
#include "core/data/dataset.h"
#include "core/gesture_memory/gesture_track.h"

#include "core/text/text_featuriser.h"

namespace gesturegen {

GestureNetworkImpl::GestureNetworkImpl(const ModelConfig& config) : config_(config) {
  // A memory not yet sized from a dataset (the trainer sizes it) gets the default slot count,
  // recorded in config_ so a checkpoint of this network says how many slots it holds.
  if (config_.dictionary.memory_size == kMemorySizedFromDataset) config_.dictionary.memory_size = kUnsizedMemorySlots;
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
    dictionary_ = register_module("dictionary", DictionaryNetwork(config_.dictionary, kTextFeatureDims, latent));
  if (config.gesture_memory.enabled) {
    if (config_.gesture_memory.entries == kMemorySizedFromDataset) config_.gesture_memory.entries = 1;
    gesture_memory_ = register_module("gesture_memory", GestureMemoryStore(config_.gesture_memory.entries));
  }
  // The decoder's per-frame retrieved input: the aligned motion of the paper's dictionary, or
  // the gesture track (the config refuses both at once; both are 28 wide).
  const bool retrieved = (config.dictionary.enabled && config.generator.retrieved_motion) || config.gesture_memory.enabled;
  static_assert(PoseGeneratorImpl::kRetrievedDims == kGestureTrackDims, "the track takes the retrieved input's place");
  generator_ = register_module("generator", PoseGenerator(config.generator, config.dictionary.enabled ? latent : 0,
                                                          retrieved ? PoseGeneratorImpl::kRetrievedDims : 0,
                                                          config.gesture_memory.enabled && config.gesture_memory.anchored));
  discriminator_ = register_module("discriminator", Discriminator(config.discriminator));
}

std::vector<torch::Tensor> GestureNetworkImpl::generator_parameters() {
  if (baseline_) return baseline_->parameters();
  std::vector<torch::Tensor> params = generator_->parameters();
  if (dictionary_)
    for (auto& p : dictionary_->query_encoder()->parameters()) params.push_back(p);
  return params;
}

MemoryRead GestureNetworkImpl::read_memory(const SegmentInputs& inputs) {
  MemoryRead read;
  if (gesture_memory_) {
    const int64_t batch = inputs.log_mel.size(0);
    read.retrieved = inputs.gesture_track.defined()
                         ? inputs.gesture_track.to(inputs.log_mel.dtype())
                         : torch::zeros({batch, kSegmentFrames, kGestureTrackDims}, inputs.log_mel.options());
  }
  if (!dictionary_) return read;
  read.lookup = dictionary_->lookup(inputs.text_feature, inputs.reader_clip);
  const bool overridden = inputs.value_override.defined();
  read.value = overridden ? inputs.value_override : read.lookup->value;
  if (config_.generator.retrieved_motion) {
    // The retrieved value's motion, moved to where its words are spoken here.
    torch::Tensor motion;
    {
      torch::NoGradGuard no_grad;
      motion = pose_autoencoder_->decode(read.value);
    }
    const torch::Tensor words = overridden ? (inputs.value_words_override.defined() ? inputs.value_words_override
                                                                                     : torch::zeros_like(read.lookup->words))
                                           : read.lookup->words;
    const AlignedMotion aligned = align_by_words(motion, inputs.word_tokens, words);
    read.retrieved = torch::cat({aligned.motion, aligned.matched.unsqueeze(2)}, 2);
  }
  return read;
}

GeneratedSegments GestureNetworkImpl::generate(const SegmentInputs& given) {
  // The network runs where its weights are; inputs from elsewhere (CPU batches of evaluation,
  // generation, the bench) come over, and their poses go back.
  const torch::Device device = gesturegen::device_of(*this), asked = gesturegen::device_of(given);
  const bool moved = device != asked;
  const SegmentInputs inputs = moved ? with_each_tensor(given, [&](const torch::Tensor& t) { return t.to(device); }) : given;
  GeneratedSegments out;
  if (baseline_) {
    out.poses = baseline_->forward(inputs);
  } else {
    MemoryRead read = read_memory(inputs);
    out.lookup = read.lookup;
    out.poses = generator_->forward(inputs.log_mel, inputs.seed, inputs.seed_mask, read.value, read.retrieved,
                                   inputs.word_features);
  }
  if (moved) out.poses = out.poses.to(asked);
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
  if (gesture_memory_) counts["gesture_memory_entries"] = self->gesture_memory_->entries();
  return counts;
}

}  // namespace gesturegen
