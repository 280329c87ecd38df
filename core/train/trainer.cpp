#include "core/train/trainer.h"

#include <algorithm>

#include "core/train/training_run.h"

namespace gesturegen {

ModelConfig sized_for(const ModelConfig& config, const Dataset& data) {
  ModelConfig sized = config;
  if (sized.dictionary.enabled && sized.dictionary.memory_size == kMemorySizedFromDataset)
    sized.dictionary.memory_size = std::max<int64_t>(data.size(Split::Train), sized.dictionary.top_k);
  auto& g = sized.generator;
  if (g.word_retrieval_similarity > 0 && g.word_vocabulary.empty()) {
    // The words the model learns gestures for: every word of a training segment, in the
    // dataset's vocabulary order (so the file is the same on every run).
    std::vector<bool> spoken(data.vocabulary().size(), false);
    for (int64_t i = 0; i < data.size(Split::Train); ++i) {
      const SegmentView segment = data.segment(Split::Train, i);
      for (int t = 0; t < kSegmentFrames; ++t)
        if (segment.word_ids[t] > 0 && size_t(segment.word_ids[t]) < spoken.size()) spoken[size_t(segment.word_ids[t])] = true;
    }
    for (size_t id = 1; id < spoken.size(); ++id)
      if (spoken[id]) g.word_vocabulary.push_back(data.vocabulary()[id]);
  }
  return sized;
}

// The steps live in training_run.h; this entry point keeps trainer.h torch-free.
TrainResult train_model(const ModelConfig& config, const Dataset& data, const TrainOptions& options) {
  return TrainingRun(config, data, options).train();
}

}  // namespace gesturegen
