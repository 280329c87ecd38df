#include "core/runtime/minilm_encoder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gesturegen::runtime {

namespace {

// A row-major rows × hidden embedding table (torch's layout) is, read column-major, hidden ×
// rows with one column per row: the same bytes.
Matrix embedding_columns(const ModelWeights& weights, const std::string& name, int64_t rows, int64_t hidden) {
  return Eigen::Map<const Matrix>(weights.floats(name, {rows, hidden}).values.data(), hidden, rows);
}

}  // namespace

MiniLmEncoder::MiniLmEncoder(const MiniLmConfig& config, const ModelWeights& weights) : config_(config) {
  const int64_t h = config.hidden;
  weights_ = weights;
  word_embeddings_ = weights.float_rows("embeddings.word_embeddings.weight", {config.vocab_size, h});
  position_embeddings_ = embedding_columns(weights, "embeddings.position_embeddings.weight", config.max_positions, h);
  token_type_embedding_ = embedding_columns(weights, "embeddings.token_type_embeddings.weight", config.type_vocab, h).col(0);
  embedding_norm_ = LayerNorm::read(weights, "embeddings.LayerNorm", h, config.layer_norm_eps);
  for (int64_t i = 0; i < config.layers; ++i)
    layers_.push_back(TransformerLayer::read_bert(weights, "encoder.layer." + std::to_string(i), h, config.heads,
                                                  config.intermediate, config.layer_norm_eps));
}

Matrix MiniLmEncoder::packed_states(const std::vector<int64_t>& ids, int64_t tokens, const std::vector<int64_t>& lengths) const {
  const int64_t batch = int64_t(lengths.size());
  if (tokens < 1 || tokens > config_.max_positions)
    throw std::invalid_argument("MiniLmEncoder: " + std::to_string(tokens) + " tokens per sentence; the model has " +
                                std::to_string(config_.max_positions) + " positions");
  if (int64_t(ids.size()) != batch * tokens)
    throw std::invalid_argument("MiniLmEncoder: the ids are not lengths.size() × tokens");
  int64_t real = 0;
  for (const int64_t length : lengths) {
    if (length < 1 || length > tokens) throw std::invalid_argument("MiniLmEncoder: a sentence length outside 1 … tokens");
    real += length;
  }
  Matrix x(config_.hidden, real);
  Vector piece(config_.hidden);
  int64_t column = 0;
  for (int64_t b = 0; b < batch; ++b)
    for (int64_t t = 0; t < lengths[size_t(b)]; ++t) {
      const int64_t id = ids[size_t(b * tokens + t)];
      if (id < 0 || id >= config_.vocab_size)
        throw std::invalid_argument("MiniLmEncoder: id " + std::to_string(id) + " is not in the vocabulary");
      word_embeddings_.read_row(id, piece.data());
      x.col(column++) = piece + position_embeddings_.col(t) + token_type_embedding_;
    }
  embedding_norm_.apply(x);
  for (const TransformerLayer& layer : layers_) x = layer.packed(x, lengths);
  return x;
}

Matrix MiniLmEncoder::token_states(const std::vector<int64_t>& ids, int64_t tokens, const std::vector<int64_t>& lengths) const {
  const Matrix packed = packed_states(ids, tokens, lengths);
  Matrix states = Matrix::Zero(config_.hidden, int64_t(lengths.size()) * tokens);
  int64_t first = 0;
  for (size_t b = 0; b < lengths.size(); ++b) {
    states.middleCols(int64_t(b) * tokens, lengths[b]) = packed.middleCols(first, lengths[b]);
    first += lengths[b];
  }
  return states;
}

Matrix MiniLmEncoder::sentence_embeddings(const std::vector<int64_t>& ids, int64_t tokens,
                                          const std::vector<int64_t>& lengths) const {
  const Matrix packed = packed_states(ids, tokens, lengths);
  Matrix embeddings(config_.hidden, int64_t(lengths.size()));
  int64_t first = 0;
  for (size_t b = 0; b < lengths.size(); ++b) {
    const Vector mean = packed.middleCols(first, lengths[b]).rowwise().mean();
    embeddings.col(int64_t(b)) = mean / std::max(mean.norm(), 1e-12f);
    first += lengths[b];
  }
  return embeddings;
}

}  // namespace gesturegen::runtime
