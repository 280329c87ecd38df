#pragma once
// The layers of gesturegen's networks, for inference only, on Eigen matrices: the same numbers
// as the libtorch modules they mirror (torch::nn::Linear, Conv1d, ConvTranspose1d, BatchNorm1d
// in eval mode, LayerNorm, leaky ReLU, exact GELU, linear interpolation with align_corners
// false), read from the same safetensors names. tests/unit/model/test_runtime_golden.cpp holds
// each one against libtorch.
//
// A batch of sequences is one matrix, channels × (batch · frames): sample b's frame t is column
// b · frames + t. So a 1-tap layer is one GEMM over the whole batch, and a convolution one GEMM
// over its unfolded input.
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "core/runtime/model_weights.h"

namespace gesturegen::runtime {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;  // column-major
using Vector = Eigen::VectorXf;
// torch's own layout for a weight matrix: reading one is a straight copy of the file's bytes.
using RowMajorMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Sequences {
  Matrix values;  // channels × (batch · frames)
  int64_t batch = 0, frames = 0;
  int64_t channels() const { return values.rows(); }
  // Sample b's frames (channels × frames).
  auto sample(int64_t b) { return values.middleCols(b * frames, frames); }
  auto sample(int64_t b) const { return values.middleCols(b * frames, frames); }
};

// The 1-d tensor `name` of `size` floats (a bias, a norm's scale), copied from where the file
// holds it. Throws InputError(weights.source(), name, …) as ModelWeights::float_data does.
Vector read_vector(const ModelWeights& weights, const std::string& name, int64_t size);

// torch::nn::Linear: weight out × in, bias out; applied to every column. The weight is torch's
// row-major matrix read in place from the mapped file (the BLAS product takes either layout), so
// opening MiniLM copies none of its 42 MB of layer weights; `storage` keeps those bytes alive.
struct Linear {
  Eigen::Map<const RowMajorMatrix> weight{nullptr, 0, 0};
  Vector bias;
  std::shared_ptr<const void> storage;

  Linear() = default;
  // `weight` points into `storage` (the weights' file or a matrix of the layer's own).
  Linear(Eigen::Map<const RowMajorMatrix> weight, Vector bias, std::shared_ptr<const void> storage);
  // A weight made in memory (a reordered copy of one read from a file).
  static Linear owning(RowMajorMatrix weight, Vector bias);
  Linear(const Linear& other);
  Linear& operator=(const Linear& other);

  static Linear read(const ModelWeights& weights, const std::string& name, int64_t in, int64_t out, bool with_bias = true);
  Matrix operator()(const Matrix& columns) const;
  int64_t in() const { return weight.cols(); }
  int64_t out() const { return weight.rows(); }
};

// torch::nn::Conv1d (zero padding, groups 1). `dilation` spaces the taps (the Trimodal text TCN's
// 2^level); read() leaves it 1, and a dilated layer sets it after reading.
struct Conv1d {
  RowMajorMatrix weight;  // out × (kernel · in): tap j, input channel c in column j · in + c
  Vector bias;
  int64_t kernel = 1, stride = 1, padding = 0, dilation = 1;
  static Conv1d read(const ModelWeights& weights, const std::string& name, int64_t in, int64_t out, int64_t kernel,
                     int64_t stride, int64_t padding);
  // From torch's weight values (out × in × kernel, row-major) and its out biases, read where they
  // lie (ModelWeights::float_data): for a layer stored in another shape with the same numbers (a
  // Conv2d whose kernel spans every input row).
  static Conv1d from_torch(const float* weight, const float* bias, int64_t in, int64_t out, int64_t kernel,
                           int64_t stride, int64_t padding);
  int64_t output_frames(int64_t frames) const { return (frames + 2 * padding - dilation * (kernel - 1) - 1) / stride + 1; }
  Sequences operator()(const Sequences& x) const;
};

// torch::nn::ConvTranspose1d (output_padding 0, dilation 1, groups 1).
struct ConvTranspose1d {
  Matrix weight;  // (kernel · out) × in: tap j, output channel o in row j · out + o
  Vector bias;
  int64_t out_channels = 0, kernel = 1, stride = 1, padding = 0;
  static ConvTranspose1d read(const ModelWeights& weights, const std::string& name, int64_t in, int64_t out,
                              int64_t kernel, int64_t stride, int64_t padding);
  int64_t output_frames(int64_t frames) const { return (frames - 1) * stride - 2 * padding + kernel; }
  Sequences operator()(const Sequences& x) const;
};

// BatchNorm1d in eval mode, folded into one scale and shift per channel (eps 1e-5, torch's).
struct BatchNorm {
  Vector scale, shift;
  static BatchNorm read(const ModelWeights& weights, const std::string& name, int64_t channels);
  void apply(Matrix& x) const;  // rows are channels
};

// torch::nn::LayerNorm over the rows of each column.
struct LayerNorm {
  Vector gamma, beta;
  double eps = 1e-5;
  static LayerNorm read(const ModelWeights& weights, const std::string& name, int64_t dims, double eps);
  void apply(Matrix& x) const;
};

void leaky_relu(Matrix& x, float negative_slope);

// Conv1d (kernel 3, padding 1) → BatchNorm → leaky ReLU 0.2: core/model/audio_encoder.h's
// ConvNorm, the block of the audio encoders and of JointEmbedding's speech encoder, stored as
// "<name>.conv" and "<name>.norm".
struct ConvNorm {
  Conv1d conv;
  BatchNorm norm;
  static ConvNorm read(const ModelWeights& weights, const std::string& name, int64_t in, int64_t out, int64_t stride);
  Sequences operator()(const Sequences& x) const;
};
void gelu(Matrix& x);  // exact: x · Φ(x), with erf

// F::interpolate(mode linear, align_corners false) along time: every sample to `frames`.
Sequences resample_frames(const Sequences& x, int64_t frames);

// Columns of samples put side by side: [a's channels; b's channels] for each column.
Sequences stack_channels(const Sequences& top, const Sequences& bottom);

}  // namespace gesturegen::runtime
