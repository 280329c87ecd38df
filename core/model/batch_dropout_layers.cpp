#include "core/model/batch_dropout_layers.h"

#include <cmath>
#include <functional>
#include <vector>

#include "core/model/batch_draws.h"

namespace gesturegen {

namespace F = torch::nn::functional;

torch::Tensor BatchDropoutImpl::forward(const torch::Tensor& x) { return batch_dropout(x, p_, is_training(), 0); }

void BatchDropoutImpl::pretty_print(std::ostream& stream) const { stream << "gesturegen::BatchDropout(p=" << p_ << ")"; }

std::tuple<torch::Tensor, torch::Tensor> gru_with_batch_dropout(torch::nn::GRU gru, const torch::Tensor& input,
                                                                 const torch::Tensor& hx) {
  const auto& o = gru->options;
  if (!gru->is_training() || o.dropout() == 0.0 || o.num_layers() == 1) return gru->forward(input, hx);
  // One layer at a time through the same kernel, with the layer's own weights: all_weights()
  // lists, per layer and direction, weight_ih, weight_hh and (with biases) bias_ih, bias_hh.
  const int64_t directions = o.bidirectional() ? 2 : 1, per_layer = directions * (o.bias() ? 4 : 2);
  const int64_t batch_dim = o.batch_first() ? 0 : 1, rows = input.size(batch_dim);
  const std::vector<torch::Tensor> weights = gru->all_weights();
  torch::Tensor x = input;
  std::vector<torch::Tensor> last_states;
  for (int64_t layer = 0; layer < o.num_layers(); ++layer) {
    const torch::Tensor h0 = hx.defined() ? hx.narrow(0, layer * directions, directions).contiguous()
                                          : torch::zeros({directions, rows, o.hidden_size()}, input.options());
    const std::vector<torch::Tensor> layer_weights(weights.begin() + layer * per_layer,
                                                   weights.begin() + (layer + 1) * per_layer);
    auto [output, state] = torch::gru(x, h0, layer_weights, o.bias(), 1, 0.0, true, o.bidirectional(), o.batch_first());
    x = layer + 1 < o.num_layers() ? batch_dropout(output, o.dropout(), true, batch_dim) : output;
    last_states.push_back(state);
  }
  return {x, torch::cat(last_states, 0)};
}

namespace {

// The layer's activation, one of torch::nn::activation_t's alternatives. `visit` is found by
// argument-dependent lookup: c10::visit for libtorch 1.13's c10::variant, std::visit for 2.x's
// std::variant.
struct ApplyActivation {
  const torch::Tensor& x;
  torch::Tensor operator()(const torch::enumtype::kGELU&) const { return F::gelu(x); }
  torch::Tensor operator()(const torch::enumtype::kReLU&) const { return torch::relu(x); }
  torch::Tensor operator()(const std::function<torch::Tensor(const torch::Tensor&)>& f) const { return f(x); }
};

torch::Tensor activation(const torch::nn::activation_t& kind, const torch::Tensor& x) {
  return visit(ApplyActivation{x}, kind);
}

// torch::nn::MultiheadAttention's self-attention over S × N × E (packed q, k, v projections, no
// key/value biases), with the dropout on the attention weights drawn per row of the batch.
torch::Tensor self_attention(torch::nn::MultiheadAttentionImpl& attention, const torch::Tensor& x, bool training) {
  const int64_t length = x.size(0), rows = x.size(1), width = x.size(2);
  const int64_t heads = attention.options.num_heads(), head_width = width / heads;
  const auto qkv = F::linear(x, attention.in_proj_weight, attention.in_proj_bias).chunk(3, -1);
  // S × N × E → (N·heads) × S × head_width, row n's heads together, as torch lays them out.
  auto by_head = [&](const torch::Tensor& t) { return t.contiguous().view({length, rows * heads, head_width}).transpose(0, 1); };
  const torch::Tensor q = by_head(qkv[0]) / std::sqrt(double(head_width)), k = by_head(qkv[1]), v = by_head(qkv[2]);
  torch::Tensor weights = torch::softmax(torch::bmm(q, k.transpose(1, 2)), -1).view({rows, heads, length, length});
  weights = batch_dropout(weights, attention.options.dropout(), training, 0).view({rows * heads, length, length});
  const torch::Tensor context = torch::bmm(weights, v).transpose(0, 1).contiguous().view({length, rows, width});
  return attention.out_proj->forward(context);
}

}  // namespace

torch::Tensor transformer_with_batch_dropout(torch::nn::TransformerEncoder encoder, const torch::Tensor& source) {
  if (!encoder->is_training()) return encoder->forward(source);
  torch::Tensor x = source;
  for (const auto& module : *encoder->layers) {
    auto& layer = *module->as<torch::nn::TransformerEncoderLayerImpl>();
    const double p = layer.options.dropout();
    x = layer.norm1->forward(x + batch_dropout(self_attention(*layer.self_attn, x, true), p, true, 1));
    const torch::Tensor hidden = batch_dropout(activation(layer.options.activation(), layer.linear1->forward(x)), p, true, 1);
    x = layer.norm2->forward(x + batch_dropout(layer.linear2->forward(hidden), p, true, 1));
  }
  if (!encoder->norm.is_empty()) x = encoder->norm.forward(x);
  return x;
}

}  // namespace gesturegen
