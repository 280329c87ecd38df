#pragma once
// A gesturegen model file opened for inference without libtorch: its config (checked as
// core/model_files/checkpoint_metadata.h checks it) and the networks generation runs, read from
// the file's tensors under the libtorch modules' names — every family `generate` runs: the
// memory-network generator with its dictionary or gesture memory (or neither: Speech2Gesture)
// and the baselines. Training-only parts (the discriminator,
// the pose autoencoder's encoder, optimiser state) are not read.
#include <filesystem>
#include <memory>

#include "core/model/model_config.h"
#include "core/runtime/baseline_networks.h"
#include "core/runtime/dictionary_memory.h"
#include "core/runtime/gesture_memory_entries.h"
#include "core/runtime/model_weights.h"
#include "core/runtime/pose_autoencoder_decoder.h"
#include "core/runtime/pose_generator_runtime.h"
#include "core/runtime/word_features.h"

namespace gesturegen::runtime {

class RuntimeModel {
 public:
  // Throws InputError naming the file and the field or tensor for a file that is not a gesturegen
  // model, or whose tensors do not fit its config.
  static std::shared_ptr<const RuntimeModel> read(const std::filesystem::path& path);
  // From weights already in memory (a live network's, handed over by the networks library).
  RuntimeModel(const ModelWeights& weights, const ModelConfig& config);

  const ModelConfig& config() const { return config_; }
  // memory-gan: the generator; a baseline family: the baseline network. Exactly one is set.
  const PoseGeneratorRuntime* generator() const { return generator_.get(); }
  const BaselineNetwork* baseline() const { return baseline_.get(); }
  const DictionaryMemory* dictionary() const { return dictionary_.get(); }        // null without one
  const PoseAutoencoderDecoder* pose_decoder() const { return pose_decoder_.get(); }  // with retrieved motion only
  const GestureMemoryEntries* gesture_memory() const { return gesture_memory_.get(); }  // null without one
  // word_retrieval_of(config), with the vocabulary's features where the file records them.
  const WordRetrieval& word_retrieval() const { return word_retrieval_; }

 private:
  ModelConfig config_;
  std::unique_ptr<PoseGeneratorRuntime> generator_;
  std::unique_ptr<BaselineNetwork> baseline_;
  std::unique_ptr<DictionaryMemory> dictionary_;
  std::unique_ptr<PoseAutoencoderDecoder> pose_decoder_;
  std::unique_ptr<GestureMemoryEntries> gesture_memory_;
  WordRetrieval word_retrieval_;
};

}  // namespace gesturegen::runtime
