#pragma once
// One post-norm transformer encoder layer with GELU, the form both of gesturegen's transformers
// take: torch::nn::TransformerEncoderLayer (the AST and Mixed audio encoders; q, k and v packed
// in one in_proj) and a BERT layer (MiniLM; q, k, v, and its norms under Hugging Face's names).
//   x ← norm1(x + out(attention(x)));  x ← norm2(x + ff2(gelu(ff1(x))))
// Tokens are columns, tokens × batch of them: sample b's token t is column b · tokens + t.
#include <cstdint>
#include <string>
#include <vector>

#include "core/runtime/sequence_layers.h"

namespace gesturegen::runtime {

struct TransformerLayer {
  int64_t heads = 1;
  Linear query, key, value, attention_output, feedforward_in, feedforward_out;
  LayerNorm attention_norm, output_norm;

  // `name` is the layer's own prefix ("encoder.layers.0"): self_attn.in_proj_weight, …
  static TransformerLayer read_torch(const ModelWeights& weights, const std::string& name, int64_t dims, int64_t heads,
                                     int64_t feedforward_dims);
  // `name` as "encoder.layer.0": attention.self.query, …, output.LayerNorm.
  static TransformerLayer read_bert(const ModelWeights& weights, const std::string& name, int64_t dims, int64_t heads,
                                    int64_t feedforward_dims, double layer_norm_eps);

  // `tokens` columns per sample. `lengths`: each sample's real tokens (the first ones, 1 …
  // tokens); keys past a sample's length get no attention. Empty: every token is real.
  Matrix operator()(const Matrix& x, int64_t tokens, const std::vector<int64_t>& lengths = {}) const;
  // Samples of different lengths packed side by side without padding: sample b is the
  // lengths[b] (≥ 1) columns after those of the samples before it, and attends to its own
  // columns only. Every column is a real token, so the projections and the feed-forward (nearly
  // all of the work) compute nothing for padding.
  Matrix packed(const Matrix& x, const std::vector<int64_t>& lengths) const;

 private:
  // One sample's columns: `queries` from `first`, of which the first `keys` are attended to.
  struct SampleSpan {
    int64_t first, queries, keys;
  };
  Matrix forward(const Matrix& x, const std::vector<SampleSpan>& samples) const;
};

}  // namespace gesturegen::runtime
