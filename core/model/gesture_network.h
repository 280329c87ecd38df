#pragma once
// The whole model of DESIGN §5 built from one ModelConfig: the pose autoencoder, the dictionary
// network (absent when config.dictionary.enabled is false: the Speech2Gesture ablation), the
// pose generation network and the discriminator. Every tensor (weights, BatchNorm statistics,
// the memory's keys/values/ages) is in named_parameters()/named_buffers() under the prefixes
// pose_autoencoder., dictionary., generator., discriminator. — which the checkpoint writes.
// A baseline family (config.family, baseline.h) holds the pose autoencoder (trained first for
// every family, so identical config + data give the identical autoencoder and FGD in its latent
// compares systems) and its baseline module under baseline.; no generator and no dictionary;
// a discriminator only where the baseline trains against one (Trimodal).
//
// Inputs: one SegmentInputs batch (segment_inputs.h). Poses are mean-subtracted dir-vecs in the
// dataset frame.
#include <optional>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "core/model/baseline.h"
#include "core/model/dictionary_network.h"
#include "core/model/discriminator.h"
#include "core/model/gesture_memory_store.h"
#include "core/model/model_config.h"
#include "core/model/pose_autoencoder.h"
#include "core/model/pose_generator.h"
#include "core/model/segment_inputs.h"

namespace gesturegen {

// What the dictionary hands the generator for a batch: the value read (or the override) and, with
// generator.retrieved_motion, that value's motion moved to where its words are spoken here.
struct MemoryRead {
  std::optional<DictionaryLookup> lookup;  // absent without a dictionary
  torch::Tensor value;                      // B × value_dims, undefined without a dictionary
  torch::Tensor retrieved;                  // B × 34 × 28: the aligned motion with retrieved_motion, the
                                            // gesture track with gesture_memory; undefined without either
};

struct GeneratedSegments {
  torch::Tensor poses;                    // B × 34 × 27, mean-subtracted
  std::optional<DictionaryLookup> lookup; // what the dictionary returned (read before any update)
};

class GestureNetworkImpl : public torch::nn::Module {
 public:
  explicit GestureNetworkImpl(const ModelConfig& config);

  // Reads the memory (never changes it) and runs the generator, or runs the baseline, on the
  // network's device; the poses come back on the device of the inputs.
  GeneratedSegments generate(const SegmentInputs& inputs);
  // The dictionary's half of generate() (memory-gan only; empty without a dictionary). No seed
  // reaches it, so long-form generation reads it for every unit at once.
  MemoryRead read_memory(const SegmentInputs& inputs);

  const ModelConfig& config() const { return config_; }
  PoseAutoencoder& pose_autoencoder() { return pose_autoencoder_; }
  DictionaryNetwork& dictionary() { return dictionary_; }   // null without a dictionary
  GestureMemoryStore& gesture_memory() { return gesture_memory_; }  // null without gesture_memory
  PoseGenerator& generator() { return generator_; }           // null for a baseline family
  std::shared_ptr<BaselineImpl>& baseline() { return baseline_; }  // null for memory-gan
  Discriminator& discriminator() { return discriminator_; }   // null where nothing trains against it
  // The parameters the "gan" stage's generator optimiser trains.
  std::vector<torch::Tensor> generator_parameters();

  // {"family": name, "audio_encoder": n, "seed_encoder": n, "decoder": n, "query_encoder": n,
  //  "pose_autoencoder": n, "discriminator": n, "generator_total": n, "memory_floats": n}
  // (0 for parts a family lacks); a baseline family's generator_total is its baseline module's
  // count, and "baseline" holds that module's part_counts(). With gesture_memory also
  // "gesture_memory_entries".
  nlohmann::json parameter_counts() const;

 private:
  ModelConfig config_;
  PoseAutoencoder pose_autoencoder_{nullptr};
  DictionaryNetwork dictionary_{nullptr};
  GestureMemoryStore gesture_memory_{nullptr};
  PoseGenerator generator_{nullptr};
  std::shared_ptr<BaselineImpl> baseline_;
  Discriminator discriminator_{nullptr};
};
TORCH_MODULE(GestureNetwork);

}  // namespace gesturegen
