#pragma once
// The dictionary network (DESIGN §5, paper §3.3; docs/model.md "Dictionary"): a memory of m
// slots (key K_i ∈ S^{d−1}, value V_i ∈ R^32 in the pose autoencoder's latent space, age
// A_i ∈ N, who wrote the value — the training segment's index in the train split and its
// source clip's index in the dataset, kNeverWritten (−1) for a slot never written — and the
// words of that segment, one hashed word token per frame, so a read can say WHEN its words are
// spoken: retrieval_alignment.h) and a query encoder q = normalise(W X + b) over the segment's
// text feature X ∈ R^384.
//
//   lookup(X, clips)  → q, the k nearest slots by cosine, V_{n1}. Ranking: written slots first,
//                       never-written (random) slots only where fewer than k written ones are
//                       eligible, and slots written by the reader's own clip (clips[i] ≥ 0,
//                       training reads only) last of all — so a training read never returns
//                       its own clip's motion while any other slot exists.
//   positive(V, Y)    → KL(softmax(n(V)/τ) ‖ softmax(n(Y)/τ)) ≤ δ, n = L2 normalisation,
//                       τ = config.temperature: the KL of eq. 6 on the latents' DIRECTIONS, so
//                       it does not follow their scale (docs/model.md maps δ to a cosine).
//   triplet_loss      → max(q·K_neg − q·K_pos + α, 0) with the first positive and the first
//                       negative neighbour under δ_triplet (config.triplet_delta); neighbours
//                       never written are neither. Keys are detached: the gradient reaches W
//                       and b only. Samples without both kinds add no term.
//   update(q, Y, who) → per sample, in batch order: all ages +1; then
//                         the sample's own slot (its segment wrote one earlier) → merge: key ←
//                           normalise(q + key), age 0 (eq. 9; the value is this sample's own);
//                         else the nearest WRITTEN slot is positive → merge (eq. 9);
//                         else a random slot among the oldest ← (q, Y, 0, who, words) (eq. 10).
//                       Never-written slots are never merged into (their random value would
//                       stay for ever) and are the oldest, so they are the first overwritten.
//
// Training calls lookup → generator → losses → update, so the generator reads the memory as it
// was BEFORE this step's update; with the own-clip rule it never retrieves its own target in
// any epoch. Everything is a buffer (keys, values, ages, slot_segment, slot_clip, slot_words): it is saved
// in the checkpoint like any weight. The random-slot RNG is seeded from the config; its state
// travels with resume checkpoints (rng_state()).
#include <cstdint>
#include <random>
#include <string>

#include <torch/torch.h>

#include "core/model/dictionary_index.h"
#include "core/model/dictionary_slots.h"
#include "core/model/model_config.h"

namespace gesturegen {


struct DictionaryLookup {
  torch::Tensor query;         // B × d, unit rows, carries the query encoder's gradient
  torch::Tensor neighbours;    // B × k slot indices in ranking order (int64)
  torch::Tensor similarities;  // B × k cosines q·K, same order (no gradient)
  torch::Tensor value;         // B × value_dims = V_{n1} (no gradient: memory is not trained)
  torch::Tensor unwritten;     // B × k bool: the neighbour was never written
  torch::Tensor own_clip;      // B × k bool: written by the reader's clip (false without clips)
  torch::Tensor words;         // B × 34 int64: the 1-NN's word tokens per frame (0 = pad)
};

// What one update did to one sample, for tests and logs.
struct DictionaryUpdate {
  int64_t slot;      // the slot that changed
  bool positive;     // merged into an existing slot (true) or overwrote an oldest slot (false)
  bool own_slot;     // the merge refreshed the slot this sample's segment wrote
};

// Who wrote a training pair: its segment's index in the train split, its clip's in the dataset,
// and the segment's words (word_token() per frame, 0 = pad).
struct PairWriters {
  torch::Tensor segment;  // B int64
  torch::Tensor clip;     // B int64
  torch::Tensor words;    // B × 34 int64
};

// Counts over the lookups and updates of an epoch, for the log (trainer).
struct RetrievalStats {
  int64_t lookups = 0;
  int64_t answered_unwritten = 0;   // the 1-NN was a never-written slot
  int64_t answered_own_clip = 0;    // the 1-NN was written by the reader's clip
  int64_t updates = 0, merges = 0, own_refreshes = 0, new_slots = 0;
  int64_t triplet_candidates = 0;   // samples with a positive and a negative among their k
  int64_t triplet_fired = 0;        // … whose term was > 0
  void add_lookup(const DictionaryLookup& lookup);
  void add_updates(const std::vector<DictionaryUpdate>& updates);
};

class DictionaryNetworkImpl : public torch::nn::Module {
 public:
  DictionaryNetworkImpl(const DictionaryConfig& config, int64_t text_dims, int64_t value_dims);

  // text_feature: B × text_dims. reader_clips: B int64 clip indices whose own slots rank last
  // (training); undefined or −1 entries exclude nothing (evaluation, generation).
  DictionaryLookup lookup(const torch::Tensor& text_feature, const torch::Tensor& reader_clips = {}) const;
  // The triplet loss; fills stats' triplet counts when given.
  torch::Tensor triplet_loss(const DictionaryLookup& lookup, const torch::Tensor& target_value,
                             RetrievalStats* stats = nullptr) const;
  std::vector<DictionaryUpdate> update(const torch::Tensor& query, const torch::Tensor& target_value,
                                       const PairWriters& writers);

  // The k best slots of unit queries (B × d) in the ranking of lookup() (reader_clips as
  // there), with their true cosines: in eval mode without reader_clips from the ANN index when
  // it pays (dictionary_index.h, never-written slots left out as the exact ranking puts them
  // last), else exact_nearest.
  std::pair<torch::Tensor, torch::Tensor> nearest(const torch::Tensor& unit_queries, int64_t k,
                                                  const torch::Tensor& reader_clips = {}) const;
  // The exact answer, the reference: scores the memory in blocks of config.lookup_chunk slots
  // (matmul + topk per block, then a merge), so a 1 M-slot memory needs no B × m matrix.
  std::pair<torch::Tensor, torch::Tensor> exact_nearest(const torch::Tensor& unit_queries, int64_t k,
                                                        const torch::Tensor& reader_clips = {}) const;
  DictionaryIndex& index() const { return index_; }

  // KL(softmax(a) ‖ softmax(b)) along the last dimension (eq. 6 on softmax distributions).
  static torch::Tensor softmax_kl(const torch::Tensor& a, const torch::Tensor& b);
  // The positive test's divergence: softmax_kl of the L2-normalised latents over τ.
  torch::Tensor value_divergence(const torch::Tensor& value, const torch::Tensor& target) const;

  torch::Tensor& keys() { return keys_; }      // m × d
  torch::Tensor& values() { return values_; }  // m × value_dims
  torch::Tensor& ages() { return ages_; }      // m (int64)
  torch::Tensor& slot_segment() { return slot_segment_; }  // m (int64), −1 = never written or unknown
  torch::Tensor& slot_clip() { return slot_clip_; }        // m (int64), kNeverWritten, kUnknownWriter or a clip
  torch::Tensor& slot_words() { return slot_words_; }      // m × 34 (int64): the writer's word tokens
  torch::nn::Linear& query_encoder() { return query_encoder_; }
  const DictionaryConfig& config() const { return config_; }
  int64_t written_slots() const;

  std::string rng_state() const;
  void set_rng_state(const std::string& state);

 private:
  DictionaryConfig config_;
  torch::nn::Linear query_encoder_{nullptr};
  torch::Tensor keys_, values_, ages_, slot_segment_, slot_clip_, slot_words_;
  std::mt19937_64 rng_;
  mutable DictionaryIndex index_;   // serves eval-mode reads; rebuilds itself when keys_ change
};
TORCH_MODULE(DictionaryNetwork);

}  // namespace gesturegen
