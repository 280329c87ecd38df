#pragma once
// The paper's baselines (core/model/baseline.h) for inference: Seq2Seq, JointEmbedding and
// Trimodal, each as its torch module computes in eval mode, read from the model file under the
// modules' names. One call per batch: a SegmentBatch → 34 frames of poses per segment.
#include <memory>

#include "core/model/model_config.h"
#include "core/runtime/segment_batch.h"
#include "core/runtime/sequence_layers.h"

namespace gesturegen::runtime {

class BaselineNetwork {
 public:
  virtual ~BaselineNetwork() = default;
  // 27 × (batch · 34): mean-subtracted dir-vecs in the dataset frame, what BaselineImpl::forward
  // answers in eval mode. Each family reads its own fields of the batch:
  //   seq2seq          word_tokens, seed, seed_mask
  //   joint-embedding  log_mel, seed, seed_mask
  //   trimodal         audio (36,267 samples a segment), word_tokens, speaker, seed, seed_mask
  // Throws std::invalid_argument for a batch whose fields do not fit (the caller's mistake: the
  // long form fills them), naming the field.
  virtual Sequences poses(const SegmentBatch& batch) const = 0;
};

// The network of config.family (not memory-gan: std::invalid_argument) with config.baseline's
// sizes. `weights` scoped to the baseline module ("baseline." of a model file). Throws
// InputError naming the file and the tensor for weights that do not fit the config.
std::unique_ptr<BaselineNetwork> read_baseline_network(const ModelWeights& weights, const ModelConfig& config);

}  // namespace gesturegen::runtime
