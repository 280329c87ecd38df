#pragma once
// The dictionary network's read (core/model/dictionary_network.h lookup) for inference: a
// segment's text feature → the query q = normalise(W X + b) → the k nearest written slots by
// cosine → the first one's value V_{n1} and words. Exact search, as libtorch's generation reads a
// memory: a 60 s clip's 30 queries against TED's 199,384 keys are one 128-wide GEMM (≈ 1.5 GFLOP).
// Never-written slots (random values) rank after every written one.
#include <cstdint>
#include <vector>

#include "core/model/model_config.h"
#include "core/runtime/sequence_layers.h"

namespace gesturegen::runtime {

struct MemoryRead {
  std::vector<std::vector<int64_t>> neighbours;  // per query: k slots, most similar first
  std::vector<std::vector<float>> similarities;  // their cosines
  Matrix values;                                 // value_dims × queries: V_{n1}
  std::vector<int64_t> words;                    // queries · 34: V_{n1}'s word tokens per frame
};

class DictionaryMemory {
 public:
  // `weights` scoped to "dictionary."; value_dims: the pose autoencoder's latent.
  DictionaryMemory(const ModelWeights& weights, const DictionaryConfig& config, int64_t text_dims, int64_t value_dims);

  // text_features: text_dims × queries.
  MemoryRead read(const Matrix& text_features) const;

  int64_t slots() const { return keys_.cols(); }

 private:
  Linear query_encoder_;
  Matrix keys_;                        // key_dims × slots (unit columns)
  Matrix values_;                      // value_dims × slots
  Vector unwritten_penalty_;           // per slot: 0, or the offset that ranks it last
  std::vector<int64_t> slot_words_;    // slots · 34
  int64_t top_k_;
};

}  // namespace gesturegen::runtime
