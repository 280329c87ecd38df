#include "core/model/gesture_memory_store.h"

#include <stdexcept>
#include <string>

#include "core/gesture_memory/gesture_window.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

GestureMemoryStoreImpl::GestureMemoryStoreImpl(int64_t entries) {
  keys_ = register_buffer("keys", torch::zeros({entries, kTextFeatureDims}, torch::kFloat16));
  motion_ = register_buffer("motion", torch::zeros({entries, kGestureWindowFrames, ted10::kPoseDims}, torch::kFloat16));
  weight_ = register_buffer("weight", torch::zeros({entries}));
  clip_ = register_buffer("clip", torch::zeros({entries}, torch::kInt32));
  word_ = register_buffer("word", torch::zeros({entries}, torch::kInt32));
  onset_ = register_buffer("onset", torch::zeros({entries}, torch::kInt32));
}

void GestureMemoryStoreImpl::set(const torch::Tensor& keys, const torch::Tensor& motion, const torch::Tensor& weight,
                                 const torch::Tensor& clip, const torch::Tensor& word, const torch::Tensor& onset) {
  for (const torch::Tensor* t : {&keys, &motion, &weight, &clip, &word, &onset})
    if (t->size(0) != entries())
      throw std::invalid_argument("GestureMemoryStore::set: " + std::to_string(t->size(0)) + " rows for " +
                                  std::to_string(entries()) + " entries");
  torch::NoGradGuard no_grad;
  keys_.copy_(keys);
  motion_.copy_(motion.reshape(motion_.sizes()));
  weight_.copy_(weight);
  clip_.copy_(clip);
  word_.copy_(word);
  onset_.copy_(onset);
}

GestureKeys GestureMemoryTables::key_view() const {
  return {keys.data_ptr<float>(), clip.data_ptr<int32_t>(), keys.size(0)};
}

const float* GestureMemoryTables::motion_of(int64_t entry) const {
  return motion.data_ptr<float>() + entry * kGestureWindowFrames * ted10::kPoseDims;
}

GestureMemoryTables tables_of(const GestureMemoryStore& store) {
  auto cpu = [](const torch::Tensor& t, torch::ScalarType type) { return t.to(torch::kCPU, type).contiguous(); };
  return {cpu(store->keys(), torch::kFloat32), cpu(store->motion(), torch::kFloat32), cpu(store->weight(), torch::kFloat32),
          cpu(store->clip(), torch::kInt32),   cpu(store->word(), torch::kInt32),     cpu(store->onset(), torch::kInt32)};
}

}  // namespace gesturegen
