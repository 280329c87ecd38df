#pragma once
// The paper's text encoder (§3.2): all-MiniLM-L6-v2, a 6-layer BERT sentence transformer, in
// libtorch's C++ frontend — the forward pass sentence-transformers runs for it:
//   embeddings  word + absolute position + token type 0, LayerNorm;
//   6 layers    post-LayerNorm BERT blocks: 12-head self-attention (padding keys masked out),
//               residual + LayerNorm, feed-forward 384 → 1536 → 384 with exact (erf) GELU,
//               residual + LayerNorm;
//   pooling     the mean of the last layer's token states over the real (unmasked) tokens,
//               [CLS] and [SEP] included;
//   normalise   divided by its Euclidean length: a unit 384-d sentence embedding.
// Inference only: no dropout, no pooler (sentence-transformers does not use BERT's pooler).
// Parameters carry the Hugging Face names (embeddings.word_embeddings.weight,
// encoder.layer.3.attention.self.query.bias, …), so weights load by name
// (core/model_files/minilm_file.h). The runtime runs the same pass without libtorch
// (core/runtime/minilm_encoder.h). Device-agnostic: move it with ->to(device).
#include <cstdint>
#include <string>

#include <torch/torch.h>

#include "core/model/minilm_config.h"

namespace gesturegen {

class MiniLmEncoderImpl : public torch::nn::Module {
 public:
  explicit MiniLmEncoderImpl(const MiniLmConfig& config);

  // ids: B × T int64 token ids ([CLS] … [SEP], then padding); mask: B × T, 1 for a real
  // token, 0 for padding (every row has at least one real token; T ≤ max_positions).
  // Returns B × hidden unit rows.
  torch::Tensor forward(const torch::Tensor& ids, const torch::Tensor& mask);
  // The last layer's token states, B × T × hidden (before pooling); zeros at padding.
  torch::Tensor token_states(const torch::Tensor& ids, const torch::Tensor& mask);

  const MiniLmConfig& config() const { return config_; }

 private:
  struct Layer {
    torch::nn::Linear query{nullptr}, key{nullptr}, value{nullptr}, attention_output{nullptr};
    torch::nn::LayerNorm attention_norm{nullptr};
    torch::nn::Linear intermediate{nullptr}, output{nullptr};
    torch::nn::LayerNorm output_norm{nullptr};
  };
  // Where a batch's real tokens sit: the per-token layers (every Linear, LayerNorm and GELU,
  // nearly all of the work) run on the real tokens alone, packed into N × hidden rows; only the
  // attention, which mixes tokens of one sentence, sees the B × T layout. rows: the real tokens'
  // indices into the B·T flattened layout, undefined when nothing is padding.
  struct TokenLayout {
    int64_t batch, length;
    torch::Tensor rows;
    torch::Tensor key_bias;  // B × 1 × 1 × T, or undefined
  };
  torch::Tensor unpack(const torch::Tensor& packed, const TokenLayout& layout) const;
  torch::Tensor layer_forward(Layer& layer, const torch::Tensor& packed, const TokenLayout& layout);

  MiniLmConfig config_;
  torch::nn::Embedding word_embeddings_{nullptr}, position_embeddings_{nullptr}, token_type_embeddings_{nullptr};
  torch::nn::LayerNorm embedding_norm_{nullptr};
  std::vector<Layer> layers_;
};
TORCH_MODULE(MiniLmEncoder);

}  // namespace gesturegen
