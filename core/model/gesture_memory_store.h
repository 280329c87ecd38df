#pragma once
// The gesture memory's entries inside a network (model_config.h GestureMemoryConfig), as buffers
// the checkpoint writes under gesture_memory.*, so a model file carries what generation needs and
// no dataset:
//   keys    entries × 384 float16: each entry's word feature in its phrase (unit rows)
//   motion  entries × kGestureWindowFrames × 27 float16: raw dir-vecs, dataset frame
//   weight  entries float32: gesture_weight of the motion (gesture_window.h)
//   clip    entries int32: the training clip (an index into config.gesture_memory.clips)
//   word    entries int32: the word (an index into config.gesture_memory.words)
//   onset   entries int32: the word's onset frame in that clip (15 fps)
// float16 halves the file; a unit key loses under 1e-3 of its cosine to it, a dir-vec under 0.03°.
#include <torch/torch.h>

#include "core/gesture_memory/gesture_retrieval.h"

namespace gesturegen {

class GestureMemoryStoreImpl : public torch::nn::Module {
 public:
  explicit GestureMemoryStoreImpl(int64_t entries);

  // Fills the buffers (training); every tensor's first dimension is entries().
  void set(const torch::Tensor& keys, const torch::Tensor& motion, const torch::Tensor& weight, const torch::Tensor& clip,
           const torch::Tensor& word, const torch::Tensor& onset);

  int64_t entries() const { return keys_.size(0); }
  const torch::Tensor& keys() const { return keys_; }
  const torch::Tensor& motion() const { return motion_; }
  const torch::Tensor& weight() const { return weight_; }
  const torch::Tensor& clip() const { return clip_; }
  const torch::Tensor& word() const { return word_; }
  const torch::Tensor& onset() const { return onset_; }

 private:
  torch::Tensor keys_, motion_, weight_, clip_, word_, onset_;
};
TORCH_MODULE(GestureMemoryStore);

// The store in float32 on the CPU, for retrieval and placement (gesture_memory/): the tensors own
// the floats the views point into, so keep this value while they are used.
struct GestureMemoryTables {
  torch::Tensor keys, motion, weight, clip, word, onset;  // contiguous CPU, float32 / int32
  GestureKeys key_view() const;
  const float* motion_of(int64_t entry) const;  // kGestureWindowFrames × 27
};
GestureMemoryTables tables_of(const GestureMemoryStore& store);

}  // namespace gesturegen
