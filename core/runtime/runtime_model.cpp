#include "core/runtime/runtime_model.h"

#include <algorithm>

#include "core/common/input_error.h"
#include "core/model_files/checkpoint_metadata.h"
#include "core/text/text_featuriser.h"

namespace gesturegen::runtime {

std::shared_ptr<const RuntimeModel> RuntimeModel::read(const std::filesystem::path& path) {
  const ModelWeights weights = ModelWeights::read(path);
  return std::make_shared<const RuntimeModel>(weights, check_checkpoint_metadata(weights.metadata(), path.string()));
}

namespace {

// The vocabulary's features as the trainer recorded them (inference.word_vocabulary_features,
// one row per vocabulary word), or null in a file from before they were recorded.
std::shared_ptr<const std::vector<TextFeature>> recorded_vocabulary_features(const ModelWeights& weights,
                                                                             const WordRetrieval& retrieval) {
  const std::string name = std::string(kInferenceTensorPrefix) + "word_vocabulary_features";
  if (!retrieval.enabled() || !weights.contains(name)) return nullptr;
  const int64_t words = int64_t(retrieval.vocabulary.size());
  const float* values = weights.float_data(name, {words, kTextFeatureDims});
  auto features = std::make_shared<std::vector<TextFeature>>(size_t(words));
  for (int64_t w = 0; w < words; ++w)
    std::copy(values + w * kTextFeatureDims, values + (w + 1) * kTextFeatureDims, (*features)[size_t(w)].begin());
  return features;
}

}  // namespace

RuntimeModel::RuntimeModel(const ModelWeights& weights, const ModelConfig& config) : config_(config) {
  word_retrieval_ = word_retrieval_of(config);
  word_retrieval_.vocabulary_features = recorded_vocabulary_features(weights, word_retrieval_);
  if (config.family != ModelFamily::MemoryGan) {
    baseline_ = read_baseline_network(weights.scoped("baseline."), config);
    return;
  }
  const int64_t latent = config.pose_autoencoder.latent_dims;
  const bool retrieved = config.dictionary.enabled && config.generator.retrieved_motion;
  // The decoder's per-frame retrieved input: the dictionary's aligned motion or the gesture track
  // (a config has at most one), the track anchoring the output when the config says so.
  const bool memory = config.gesture_memory.enabled;
  generator_ = std::make_unique<PoseGeneratorRuntime>(weights.scoped("generator."), config.generator,
                                                      config.dictionary.enabled ? latent : 0,
                                                      retrieved || memory ? PoseGeneratorRuntime::kRetrievedDims : 0,
                                                      memory && config.gesture_memory.anchored);
  if (memory) gesture_memory_ = std::make_unique<GestureMemoryEntries>(weights.scoped("gesture_memory."), config.gesture_memory);
  if (config.dictionary.enabled)
    dictionary_ = std::make_unique<DictionaryMemory>(weights.scoped("dictionary."), config.dictionary, kTextFeatureDims, latent);
  if (retrieved)
    pose_decoder_ = std::make_unique<PoseAutoencoderDecoder>(weights.scoped("pose_autoencoder."), config.pose_autoencoder);
}

}  // namespace gesturegen::runtime
