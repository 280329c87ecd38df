#include "core/model/minilm_encoder.h"

#include <cmath>
#include <limits>

namespace gesturegen {

namespace nn = torch::nn;

MiniLmEncoderImpl::MiniLmEncoderImpl(const MiniLmConfig& config) : config_(config) {
  const int64_t h = config.hidden;
  auto norm = [&] { return nn::LayerNorm(nn::LayerNormOptions({h}).eps(config.layer_norm_eps)); };
  // Children named as in the Hugging Face BertModel, so every parameter's name is its name there.
  auto embeddings = register_module("embeddings", std::make_shared<nn::Module>());
  word_embeddings_ = embeddings->register_module("word_embeddings", nn::Embedding(config.vocab_size, h));
  position_embeddings_ = embeddings->register_module("position_embeddings", nn::Embedding(config.max_positions, h));
  token_type_embeddings_ = embeddings->register_module("token_type_embeddings", nn::Embedding(config.type_vocab, h));
  embedding_norm_ = embeddings->register_module("LayerNorm", norm());
  auto encoder = register_module("encoder", std::make_shared<nn::Module>());
  auto layer_list = encoder->register_module("layer", std::make_shared<nn::Module>());
  for (int64_t i = 0; i < config.layers; ++i) {
    auto block = layer_list->register_module(std::to_string(i), std::make_shared<nn::Module>());
    auto attention = block->register_module("attention", std::make_shared<nn::Module>());
    auto self = attention->register_module("self", std::make_shared<nn::Module>());
    auto attention_out = attention->register_module("output", std::make_shared<nn::Module>());
    auto intermediate = block->register_module("intermediate", std::make_shared<nn::Module>());
    auto output = block->register_module("output", std::make_shared<nn::Module>());
    Layer layer;
    layer.query = self->register_module("query", nn::Linear(h, h));
    layer.key = self->register_module("key", nn::Linear(h, h));
    layer.value = self->register_module("value", nn::Linear(h, h));
    layer.attention_output = attention_out->register_module("dense", nn::Linear(h, h));
    layer.attention_norm = attention_out->register_module("LayerNorm", norm());
    layer.intermediate = intermediate->register_module("dense", nn::Linear(h, config.intermediate));
    layer.output = output->register_module("dense", nn::Linear(config.intermediate, h));
    layer.output_norm = output->register_module("LayerNorm", norm());
    layers_.push_back(layer);
  }
  eval();  // inference only: no dropout exists, but BatchNorm-like state must never train
}

torch::Tensor MiniLmEncoderImpl::unpack(const torch::Tensor& packed, const TokenLayout& layout) const {
  if (!layout.rows.defined()) return packed.view({layout.batch, layout.length, config_.hidden});
  return torch::zeros({layout.batch * layout.length, config_.hidden}, packed.options())
      .index_copy_(0, layout.rows, packed)
      .view({layout.batch, layout.length, config_.hidden});
}

torch::Tensor MiniLmEncoderImpl::layer_forward(Layer& layer, const torch::Tensor& x, const TokenLayout& layout) {
  const int64_t b = layout.batch, t = layout.length, heads = config_.heads, d = config_.hidden / heads;
  auto split_heads = [&](const torch::Tensor& y) { return unpack(y, layout).view({b, t, heads, d}).transpose(1, 2); };  // B×h×T×d
  const torch::Tensor q = split_heads(layer.query->forward(x));
  const torch::Tensor k = split_heads(layer.key->forward(x));
  const torch::Tensor v = split_heads(layer.value->forward(x));
  torch::Tensor scores = torch::matmul(q, k.transpose(-1, -2)) / std::sqrt(double(d));
  if (layout.key_bias.defined()) scores = scores + layout.key_bias;
  torch::Tensor context = torch::matmul(torch::softmax(scores, -1), v).transpose(1, 2).reshape({b * t, config_.hidden});
  if (layout.rows.defined()) context = context.index_select(0, layout.rows);
  const torch::Tensor attended = layer.attention_norm->forward(layer.attention_output->forward(context) + x);
  const torch::Tensor hidden = torch::gelu(layer.intermediate->forward(attended));  // exact erf GELU
  return layer.output_norm->forward(layer.output->forward(hidden) + attended);
}

torch::Tensor MiniLmEncoderImpl::token_states(const torch::Tensor& ids, const torch::Tensor& mask) {
  TORCH_CHECK(ids.dim() == 2 && ids.sizes() == mask.sizes(), "MiniLM: ids and mask must both be B x T");
  const int64_t t = ids.size(1);
  TORCH_CHECK(t <= config_.max_positions, "MiniLM: ", t, " tokens exceed the ", config_.max_positions, " positions");
  const torch::Tensor positions = torch::arange(t, ids.options().dtype(torch::kInt64));
  torch::Tensor x = word_embeddings_->forward(ids) + position_embeddings_->forward(positions).unsqueeze(0) +
                    token_type_embeddings_->weight[0];
  TokenLayout layout{ids.size(0), t, {}, {}};
  x = x.reshape({layout.batch * t, config_.hidden});
  // Padding keys get the lowest float added to their scores (as the reference does), so their
  // softmax weight is exactly 0; without padding there is nothing to mask or pack.
  const torch::Tensor real = mask.to(x.scalar_type());
  if (real.min().item<float>() < 1) {
    layout.key_bias = ((1.0 - real) * std::numeric_limits<float>::lowest()).view({layout.batch, 1, 1, t});
    layout.rows = mask.reshape({-1}).nonzero().squeeze(1);
    x = x.index_select(0, layout.rows);
  }
  x = embedding_norm_->forward(x);
  for (Layer& layer : layers_) x = layer_forward(layer, x, layout);
  // Padding positions come back as zeros (the reference leaves values there that no pooling reads).
  return unpack(x, layout);
}

torch::Tensor MiniLmEncoderImpl::forward(const torch::Tensor& ids, const torch::Tensor& mask) {
  const torch::Tensor states = token_states(ids, mask);
  const torch::Tensor weights = mask.to(states.scalar_type()).unsqueeze(-1);  // B × T × 1
  const torch::Tensor mean = (states * weights).sum(1) / weights.sum(1).clamp_min(1e-9);
  return torch::nn::functional::normalize(mean, torch::nn::functional::NormalizeFuncOptions().p(2).dim(1).eps(1e-12));
}

}  // namespace gesturegen
