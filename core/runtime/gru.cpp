#include "core/runtime/gru.h"

#include <stdexcept>

namespace gesturegen::runtime {

namespace {

// torch's row-major rows × columns matrix `name`, copied from where the file holds it.
Matrix read_matrix(const ModelWeights& weights, const std::string& name, int64_t rows, int64_t columns) {
  return Eigen::Map<const RowMajorMatrix>(weights.float_data(name, {rows, columns}), rows, columns);
}

Matrix sigmoid(const Matrix& x) { return (1.f / (1.f + (-x.array()).exp())).matrix(); }

}  // namespace

Matrix GruCell::step(const Matrix& input_gates, const Matrix& state) const {
  const int64_t h = hidden();
  Matrix hidden_gates(3 * h, state.cols());
  hidden_gates.noalias() = hidden_weight * state;
  hidden_gates.colwise() += hidden_bias;
  const Matrix reset = sigmoid(input_gates.topRows(h) + hidden_gates.topRows(h));
  const Matrix update = sigmoid(input_gates.middleRows(h, h) + hidden_gates.middleRows(h, h));
  // The reset gate scales the hidden term with its bias (torch's form, not the paper's r ⊙ h).
  const Matrix candidate =
      (input_gates.bottomRows(h).array() + reset.array() * hidden_gates.bottomRows(h).array()).tanh().matrix();
  return ((1.f - update.array()) * candidate.array() + update.array() * state.array()).matrix();
}

Gru Gru::read(const ModelWeights& weights, const std::string& name, int64_t input, int64_t hidden, int64_t layers,
              bool bidirectional) {
  Gru gru;
  gru.hidden_ = hidden, gru.layers_ = layers, gru.bidirectional_ = bidirectional;
  for (int64_t layer = 0; layer < layers; ++layer) {
    // A deeper layer reads the layer below's output, both directions side by side.
    const int64_t in = layer == 0 ? input : gru.directions() * hidden;
    for (int64_t direction = 0; direction < gru.directions(); ++direction) {
      const std::string suffix = "_l" + std::to_string(layer) + (direction == 1 ? "_reverse" : "");
      GruCell cell;
      cell.input_weight = read_matrix(weights, name + ".weight_ih" + suffix, 3 * hidden, in);
      cell.hidden_weight = read_matrix(weights, name + ".weight_hh" + suffix, 3 * hidden, hidden);
      cell.input_bias = read_vector(weights, name + ".bias_ih" + suffix, 3 * hidden);
      cell.hidden_bias = read_vector(weights, name + ".bias_hh" + suffix, 3 * hidden);
      gru.cells_.push_back(std::move(cell));
    }
  }
  return gru;
}

Sequences Gru::operator()(const Sequences& x, std::vector<Matrix>* state) const {
  const int64_t batch = x.batch, frames = x.frames, directions = this->directions();
  const size_t states = size_t(layers_ * directions);
  if (state && !state->empty() && state->size() != states)
    throw std::logic_error("Gru: the initial state has " + std::to_string(state->size()) + " entries, not " +
                           std::to_string(states));
  std::vector<Matrix> final_states;
  Sequences layer_input = x;
  for (int64_t layer = 0; layer < layers_; ++layer) {
    Sequences output{Matrix(directions * hidden_, batch * frames), batch, frames};
    for (int64_t direction = 0; direction < directions; ++direction) {
      const size_t index = size_t(layer * directions + direction);
      const GruCell& cell = cells_[index];
      if (layer_input.channels() != cell.input_weight.cols()) throw std::logic_error("Gru: input width does not match the weights");
      // The input's gate terms for every frame at once: one GEMM; only the recurrence is serial.
      Matrix input_gates(3 * hidden_, batch * frames);
      input_gates.noalias() = cell.input_weight * layer_input.values;
      input_gates.colwise() += cell.input_bias;
      Matrix h = state && !state->empty() ? (*state)[index] : Matrix::Zero(hidden_, batch);
      Matrix gates_now(3 * hidden_, batch);
      for (int64_t step = 0; step < frames; ++step) {
        const int64_t t = direction == 0 ? step : frames - 1 - step;
        for (int64_t b = 0; b < batch; ++b) gates_now.col(b) = input_gates.col(b * frames + t);
        h = cell.step(gates_now, h);
        for (int64_t b = 0; b < batch; ++b) output.values.block(direction * hidden_, b * frames + t, hidden_, 1) = h.col(b);
      }
      final_states.push_back(std::move(h));
    }
    layer_input = std::move(output);
  }
  if (state) *state = std::move(final_states);
  return layer_input;
}

}  // namespace gesturegen::runtime
