#include "core/runtime/runtime_model.h"

#include "core/common/input_error.h"
#include "core/model_files/checkpoint_metadata.h"
#include "core/text/text_featuriser.h"

namespace gesturegen::runtime {

std::shared_ptr<const RuntimeModel> RuntimeModel::read(const std::filesystem::path& path) {
  const ModelWeights weights = ModelWeights::read(path);
  return std::make_shared<const RuntimeModel>(weights, check_checkpoint_metadata(weights.metadata(), path.string()));
}

RuntimeModel::RuntimeModel(const ModelWeights& weights, const ModelConfig& config) : config_(config) {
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
