#pragma once
// torch::nn::GRU for inference (no dropout between layers: eval mode), read from the same
// safetensors names: weight_ih_l{k}, weight_hh_l{k}, bias_ih_l{k}, bias_hh_l{k}, with the suffix
// _reverse for the backward direction of a bidirectional layer. Each weight holds the three gates
// stacked in torch's order r, z, n:
//   r = σ(W_ir x + b_ir + W_hr h + b_hr)      z = σ(W_iz x + b_iz + W_hz h + b_hz)
//   n = tanh(W_in x + b_in + r ⊙ (W_hn h + b_hn))      h ← (1 − z) ⊙ n + z ⊙ h
// Sequences in the runtime's layout (sequence_layers.h): sample b's frame t is column b · frames + t.
#include <cstdint>
#include <string>
#include <vector>

#include "core/runtime/sequence_layers.h"

namespace gesturegen::runtime {

// One direction of one layer.
struct GruCell {
  Matrix input_weight;   // 3 hidden × input, gates r, z, n
  Matrix hidden_weight;  // 3 hidden × hidden
  Vector input_bias, hidden_bias;
  int64_t hidden() const { return hidden_weight.cols(); }
  // The next state (hidden × batch) from the current one and the input's gate terms
  // W_ih x + b_ih (3 hidden × batch).
  Matrix step(const Matrix& input_gates, const Matrix& state) const;
};

class Gru {
 public:
  // `name` is the module's prefix ("decoder"); sizes as torch::nn::GRUOptions takes them.
  static Gru read(const ModelWeights& weights, const std::string& name, int64_t input, int64_t hidden, int64_t layers,
                  bool bidirectional);

  int64_t hidden() const { return hidden_; }
  int64_t layers() const { return layers_; }
  int64_t directions() const { return bidirectional_ ? 2 : 1; }

  // input × (batch · frames) → (directions · hidden) × (batch · frames): each frame's top-layer
  // state, forward direction in the first hidden rows and backward below, as torch's output.
  // `state`, when given, holds layers · directions matrices (hidden × batch) in h_n's order
  // (layer-major, forward before backward): the initial states on the way in (empty: zeros) and
  // the final ones on the way out.
  Sequences operator()(const Sequences& x, std::vector<Matrix>* state = nullptr) const;

 private:
  std::vector<GruCell> cells_;  // h_n's order
  int64_t hidden_ = 0, layers_ = 0;
  bool bidirectional_ = false;
};

}  // namespace gesturegen::runtime
