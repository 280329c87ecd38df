#pragma once
// The paper's text encoder (§3.2, all-MiniLM-L6-v2) on the runtime: the forward pass of
// core/model/minilm_encoder.h without libtorch, from the same Hugging Face tensors
// (core/model_files/minilm_file_metadata.h names them):
//   embeddings  word + absolute position + token type 0, LayerNorm;
//   layers      post-norm BERT blocks (transformer_layer.h, read_bert), padding keys masked;
//   pooling     the mean of the last layer's states over each sentence's real tokens;
//   normalise   divided by its Euclidean length (at least 1e-12): a unit sentence embedding.
// tests/unit/model/test_runtime_minilm.cpp holds it to the libtorch encoder within 1e-4.
//
// A batch is `tokens` ids per sentence, padded: sentence b's token t is id b · tokens + t, and
// column b · tokens + t of the token states (sequence_layers.h's layout). Inside, the real
// tokens are packed side by side (TransformerLayer::packed), as the libtorch encoder packs them:
// every projection is one GEMM over all the batch's real tokens and none is spent on padding;
// only attention looks at one sentence at a time.
#include <cstdint>
#include <vector>

#include "core/model/minilm_config.h"
#include "core/runtime/model_weights.h"
#include "core/runtime/sequence_layers.h"
#include "core/runtime/transformer_layer.h"

namespace gesturegen::runtime {

class MiniLmEncoder {
 public:
  // Reads the tensors of minilm_tensor_shapes(config) from `weights`. Throws
  // InputError(weights.source(), name, …) for one that is missing or of another shape.
  MiniLmEncoder(const MiniLmConfig& config, const ModelWeights& weights);

  // ids: batch × tokens WordPiece ids, row-major ([CLS] … [SEP], then padding, never read);
  // lengths: each sentence's real ids (1 … tokens), so batch = lengths.size(); tokens ≤ the
  // config's max_positions. Throws std::invalid_argument otherwise.
  // The last layer's token states, hidden × (batch · tokens); zeros at padding.
  Matrix token_states(const std::vector<int64_t>& ids, int64_t tokens, const std::vector<int64_t>& lengths) const;
  // Each sentence's unit embedding, hidden × batch.
  Matrix sentence_embeddings(const std::vector<int64_t>& ids, int64_t tokens, const std::vector<int64_t>& lengths) const;

  const MiniLmConfig& config() const { return config_; }

 private:
  // The last layer's states of the real tokens alone, hidden × Σ lengths, sentence after sentence.
  Matrix packed_states(const std::vector<int64_t>& ids, int64_t tokens, const std::vector<int64_t>& lengths) const;

  MiniLmConfig config_;
  // vocab × hidden, one row per piece, read where the file holds it (widened row by row from a
  // float16 file), since a sentence reads a handful of its 30,522 rows. `weights_` keeps the
  // bytes alive.
  ModelWeights weights_;
  FloatRows word_embeddings_;
  Matrix position_embeddings_;  // hidden × max_positions
  Vector token_type_embedding_;  // type 0's: every sentence is one segment
  LayerNorm embedding_norm_;
  std::vector<TransformerLayer> layers_;
};

}  // namespace gesturegen::runtime
