#pragma once
// The dictionary network (DESIGN §5, paper §3.3): a memory of m slots (key K_i ∈ S^{d−1},
// value V_i ∈ R^32 in the pose autoencoder's latent space, age A_i ∈ N) and a query encoder
// q = normalise(W X + b) over the segment's text feature X ∈ R^384.
//
//   lookup(X)        → q, the k nearest slots by cosine (= dot product, both unit), V_{n1}.
//   triplet_loss     → max(q·K_neg − q·K_pos + α, 0) with the first positive and the first
//                      negative neighbour (KL(softmax V_nj ‖ softmax Y) ≤ δ is positive); keys
//                      are detached, so its gradient reaches W and b only. Samples whose k
//                      neighbours hold no positive or no negative add no term.
//   update(q, Y)     → per sample, in batch order: all ages +1; the 1-NN is positive → its key
//                      ← normalise(q + key), age 0; negative → a random slot among the oldest
//                      ← (q, Y, 0). Only that one slot changes.
//
// Training calls lookup → generator → losses → update, so the generator reads the memory as it
// was BEFORE this step's update and never retrieves its own target. The memory is registered as
// buffers (keys, values, ages): it is saved in the checkpoint like any weight. The random-slot
// RNG is seeded from the config; its state travels with resume checkpoints (rng_state()).
#include <cstdint>
#include <random>
#include <string>

#include <torch/torch.h>

#include "core/model/dictionary_index.h"
#include "core/model/model_config.h"

namespace gesturegen {

struct DictionaryLookup {
  torch::Tensor query;         // B × d, unit rows, carries the query encoder's gradient
  torch::Tensor neighbours;    // B × k slot indices, most similar first (int64)
  torch::Tensor similarities;  // B × k cosines, same order (no gradient)
  torch::Tensor value;         // B × value_dims = V_{n1} (no gradient: memory is not trained)
};

// What one update did to one sample, for tests and logs.
struct DictionaryUpdate {
  int64_t slot;      // the slot that changed
  bool positive;     // merged into the 1-NN (true) or overwrote an oldest slot (false)
};

class DictionaryNetworkImpl : public torch::nn::Module {
 public:
  DictionaryNetworkImpl(const DictionaryConfig& config, int64_t text_dims, int64_t value_dims);

  DictionaryLookup lookup(const torch::Tensor& text_feature) const;   // B × text_dims
  torch::Tensor triplet_loss(const DictionaryLookup& lookup, const torch::Tensor& target_value) const;
  std::vector<DictionaryUpdate> update(const torch::Tensor& query, const torch::Tensor& target_value);

  // The k nearest slots of unit queries (B × d) by cosine, most similar first: in eval mode from
  // the ANN index when it pays (dictionary_index.h), else exact_nearest.
  std::pair<torch::Tensor, torch::Tensor> nearest(const torch::Tensor& unit_queries, int64_t k) const;
  // The exact answer, the reference: scores the memory in blocks of config.lookup_chunk slots
  // (matmul + topk per block, then a merge), so a 1 M-slot memory needs no B × m matrix.
  std::pair<torch::Tensor, torch::Tensor> exact_nearest(const torch::Tensor& unit_queries, int64_t k) const;
  DictionaryIndex& index() const { return index_; }

  // KL(softmax(a) ‖ softmax(b)) along the last dimension.
  static torch::Tensor softmax_kl(const torch::Tensor& a, const torch::Tensor& b);

  torch::Tensor& keys() { return keys_; }      // m × d
  torch::Tensor& values() { return values_; }  // m × value_dims
  torch::Tensor& ages() { return ages_; }      // m (int64)
  torch::nn::Linear& query_encoder() { return query_encoder_; }
  const DictionaryConfig& config() const { return config_; }

  std::string rng_state() const;
  void set_rng_state(const std::string& state);

 private:
  DictionaryConfig config_;
  torch::nn::Linear query_encoder_{nullptr};
  torch::Tensor keys_, values_, ages_;
  std::mt19937_64 rng_;
  mutable DictionaryIndex index_;   // serves eval-mode reads; rebuilds itself when keys_ change
};
TORCH_MODULE(DictionaryNetwork);

}  // namespace gesturegen
