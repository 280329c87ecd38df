#include "core/runtime/transformer_layer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gesturegen::runtime {

namespace {

// Rows [first, first + count) of a packed torch projection as a Linear of its own.
// Rows of a row-major matrix are contiguous, so the part is a view of the same bytes.
Linear projection_rows(const Eigen::Map<const RowMajorMatrix>& weight, const Eigen::Map<const Vector>& bias, int64_t first,
                       int64_t count, std::shared_ptr<const void> storage) {
  return {Eigen::Map<const RowMajorMatrix>(weight.data() + first * weight.cols(), count, weight.cols()),
          bias.segment(first, count), std::move(storage)};
}

}  // namespace

TransformerLayer TransformerLayer::read_torch(const ModelWeights& weights, const std::string& name, int64_t dims,
                                              int64_t heads, int64_t feedforward_dims) {
  if (heads < 1 || dims % heads != 0) throw std::logic_error("TransformerLayer: heads must divide the model dims");
  constexpr double kEps = 1e-5;  // TransformerEncoderLayer's layer_norm_eps
  TransformerLayer layer;
  layer.heads = heads;
  // q, k and v packed in one projection (in_proj_weight, in_proj_bias), in that order.
  const float* w = weights.float_data(name + ".self_attn.in_proj_weight", {3 * dims, dims});
  const float* b = weights.float_data(name + ".self_attn.in_proj_bias", {3 * dims});
  const Eigen::Map<const RowMajorMatrix> in_weight(w, 3 * dims, dims);
  const Eigen::Map<const Vector> in_bias(b, 3 * dims);
  layer.query = projection_rows(in_weight, in_bias, 0, dims, weights.storage());
  layer.key = projection_rows(in_weight, in_bias, dims, dims, weights.storage());
  layer.value = projection_rows(in_weight, in_bias, 2 * dims, dims, weights.storage());
  layer.attention_output = Linear::read(weights, name + ".self_attn.out_proj", dims, dims);
  layer.feedforward_in = Linear::read(weights, name + ".linear1", dims, feedforward_dims);
  layer.feedforward_out = Linear::read(weights, name + ".linear2", feedforward_dims, dims);
  layer.attention_norm = LayerNorm::read(weights, name + ".norm1", dims, kEps);
  layer.output_norm = LayerNorm::read(weights, name + ".norm2", dims, kEps);
  return layer;
}

TransformerLayer TransformerLayer::read_bert(const ModelWeights& weights, const std::string& name, int64_t dims,
                                             int64_t heads, int64_t feedforward_dims, double layer_norm_eps) {
  if (heads < 1 || dims % heads != 0) throw std::logic_error("TransformerLayer: heads must divide the model dims");
  TransformerLayer layer;
  layer.heads = heads;
  layer.query = Linear::read(weights, name + ".attention.self.query", dims, dims);
  layer.key = Linear::read(weights, name + ".attention.self.key", dims, dims);
  layer.value = Linear::read(weights, name + ".attention.self.value", dims, dims);
  layer.attention_output = Linear::read(weights, name + ".attention.output.dense", dims, dims);
  layer.attention_norm = LayerNorm::read(weights, name + ".attention.output.LayerNorm", dims, layer_norm_eps);
  layer.feedforward_in = Linear::read(weights, name + ".intermediate.dense", dims, feedforward_dims);
  layer.feedforward_out = Linear::read(weights, name + ".output.dense", feedforward_dims, dims);
  layer.output_norm = LayerNorm::read(weights, name + ".output.LayerNorm", dims, layer_norm_eps);
  return layer;
}

Matrix TransformerLayer::operator()(const Matrix& x, int64_t tokens, const std::vector<int64_t>& lengths) const {
  if (tokens < 1 || x.cols() % tokens != 0)
    throw std::logic_error("TransformerLayer: the columns are not whole samples of `tokens`");
  const int64_t batch = x.cols() / tokens;
  if (!lengths.empty() && int64_t(lengths.size()) != batch) throw std::logic_error("TransformerLayer: one length per sample");
  std::vector<SampleSpan> samples;
  for (int64_t b = 0; b < batch; ++b) {
    const int64_t real = lengths.empty() ? tokens : lengths[size_t(b)];
    // A sample with no real token has no key to attend to; one longer than `tokens` would read
    // the next sample's.
    if (real < 1 || real > tokens) throw std::logic_error("TransformerLayer: a length outside 1 … tokens");
    samples.push_back({b * tokens, tokens, real});
  }
  return forward(x, samples);
}

Matrix TransformerLayer::packed(const Matrix& x, const std::vector<int64_t>& lengths) const {
  std::vector<SampleSpan> samples;
  int64_t first = 0;
  for (const int64_t length : lengths) {
    if (length < 1) throw std::logic_error("TransformerLayer: a packed sample without tokens");
    samples.push_back({first, length, length});
    first += length;
  }
  if (first != x.cols()) throw std::logic_error("TransformerLayer: the lengths do not add up to the columns");
  return forward(x, samples);
}

Matrix TransformerLayer::forward(const Matrix& x, const std::vector<SampleSpan>& samples) const {
  const int64_t dims = x.rows(), head_dims = dims / heads;
  const Matrix q = query(x), k = key(x), v = value(x);
  const float scale = float(1.0 / std::sqrt(double(head_dims)));
  int64_t most_queries = 0, most_keys = 0;
  for (const SampleSpan& sample : samples) {
    most_queries = std::max(most_queries, sample.queries);
    most_keys = std::max(most_keys, sample.keys);
  }
  Matrix context(dims, x.cols());
  Matrix scores(most_keys, most_queries);  // keys × queries: each column one query's softmax
  for (const SampleSpan& sample : samples) {
    for (int64_t h = 0; h < heads; ++h) {
      const auto qh = q.block(h * head_dims, sample.first, head_dims, sample.queries);
      const auto kh = k.block(h * head_dims, sample.first, head_dims, sample.keys);
      const auto vh = v.block(h * head_dims, sample.first, head_dims, sample.keys);
      auto s = scores.topLeftCorner(sample.keys, sample.queries);
      // A sentence's heads are products of a few dozen numbers a side: Eigen's own loops, where
      // a BLAS call each (12 heads × 2 per sentence and layer) cost more in calls than in sums.
      s.noalias() = kh.transpose().lazyProduct(qh);
      s *= scale;
      for (int64_t t = 0; t < sample.queries; ++t) {
        auto column = s.col(t);
        column = (column.array() - column.maxCoeff()).exp().matrix();
        column /= column.sum();
      }
      context.block(h * head_dims, sample.first, head_dims, sample.queries).noalias() = vh.lazyProduct(s);
    }
  }
  Matrix attended = attention_output(context) + x;
  attention_norm.apply(attended);
  Matrix hidden = feedforward_in(attended);
  gelu(hidden);
  Matrix out = feedforward_out(hidden) + attended;
  output_norm.apply(out);
  return out;
}

}  // namespace gesturegen::runtime
