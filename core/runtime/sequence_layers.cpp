#include "core/runtime/sequence_layers.h"

#include <cmath>
#include <new>
#include <stdexcept>
#include <utility>

#include <unsupported/Eigen/SpecialFunctions>  // the vectorised float erf of gelu()

namespace gesturegen::runtime {

Vector read_vector(const ModelWeights& weights, const std::string& name, int64_t size) {
  return Eigen::Map<const Vector>(weights.float_data(name, {size}), size);
}

namespace {

Vector bias_or_zero(const ModelWeights& weights, const std::string& name, int64_t out, bool with_bias) {
  return with_bias ? read_vector(weights, name + ".bias", out) : Vector::Zero(out);
}

}  // namespace

Linear::Linear(Eigen::Map<const RowMajorMatrix> weight, Vector bias, std::shared_ptr<const void> storage)
    : weight(weight), bias(std::move(bias)), storage(std::move(storage)) {}

Linear Linear::owning(RowMajorMatrix weight, Vector bias) {
  auto owned = std::make_shared<const RowMajorMatrix>(std::move(weight));
  return {Eigen::Map<const RowMajorMatrix>(owned->data(), owned->rows(), owned->cols()), std::move(bias), owned};
}

Linear::Linear(const Linear& other) : weight(other.weight), bias(other.bias), storage(other.storage) {}

Linear& Linear::operator=(const Linear& other) {
  // A Map's own assignment would copy the values into the memory it points at; pointing this
  // one at the other's memory is Eigen's placement-new idiom.
  new (&weight) Eigen::Map<const RowMajorMatrix>(other.weight.data(), other.weight.rows(), other.weight.cols());
  bias = other.bias;
  storage = other.storage;
  return *this;
}

Linear Linear::read(const ModelWeights& weights, const std::string& name, int64_t in, int64_t out, bool with_bias) {
  const float* weight = weights.float_data(name + ".weight", {out, in});  // asked first: named first
  return {Eigen::Map<const RowMajorMatrix>(weight, out, in), bias_or_zero(weights, name, out, with_bias),
          weights.storage()};
}

Matrix Linear::operator()(const Matrix& columns) const {
  Matrix y(weight.rows(), columns.cols());
  y.noalias() = weight * columns;
  y.colwise() += bias;
  return y;
}

Conv1d Conv1d::read(const ModelWeights& weights, const std::string& name, int64_t in, int64_t out, int64_t kernel,
                    int64_t stride, int64_t padding) {
  // Reordered straight from the mapped file: no converted copy of the weights is made first.
  const float* weight = weights.float_data(name + ".weight", {out, in, kernel});  // asked first: named first
  return from_torch(weight, weights.float_data(name + ".bias", {out}), in, out, kernel, stride, padding);
}

Conv1d Conv1d::from_torch(const float* w, const float* bias, int64_t in, int64_t out, int64_t kernel, int64_t stride,
                          int64_t padding) {
  Conv1d conv;
  conv.weight.resize(out, kernel * in);
  // Written in its own (row-major) order, reading torch's a few floats apart: a model's
  // convolutions are read in one pass over their weights.
  float* row = conv.weight.data();
  for (int64_t o = 0; o < out; ++o)
    for (int64_t j = 0; j < kernel; ++j)
      for (int64_t c = 0; c < in; ++c) *row++ = w[(o * in + c) * kernel + j];
  conv.bias = Eigen::Map<const Vector>(bias, out);
  conv.kernel = kernel, conv.stride = stride, conv.padding = padding;
  return conv;
}

Sequences Conv1d::operator()(const Sequences& x) const {
  const int64_t in = x.channels(), frames_out = output_frames(x.frames);
  if (in * kernel != weight.cols()) throw std::logic_error("Conv1d: input channels do not match the weights");
  Sequences y{Matrix(weight.rows(), x.batch * frames_out), x.batch, frames_out};
  if (kernel == 1 && stride == 1 && padding == 0) {
    y.values.noalias() = weight * x.values;
  } else {
    // Unfolded input: for each output column, the kernel's input frames stacked tap by tap.
    Matrix unfolded = Matrix::Zero(kernel * in, x.batch * frames_out);
    for (int64_t b = 0; b < x.batch; ++b)
      for (int64_t t = 0; t < frames_out; ++t)
        for (int64_t j = 0; j < kernel; ++j) {
          const int64_t source = t * stride - padding + j * dilation;
          if (source >= 0 && source < x.frames)
            unfolded.block(j * in, b * frames_out + t, in, 1) = x.values.col(b * x.frames + source);
        }
    y.values.noalias() = weight * unfolded;
  }
  y.values.colwise() += bias;
  return y;
}

ConvTranspose1d ConvTranspose1d::read(const ModelWeights& weights, const std::string& name, int64_t in, int64_t out,
                                      int64_t kernel, int64_t stride, int64_t padding) {
  const float* w = weights.float_data(name + ".weight", {in, out, kernel});
  ConvTranspose1d conv;
  conv.weight.resize(kernel * out, in);
  for (int64_t c = 0; c < in; ++c)
    for (int64_t o = 0; o < out; ++o)
      for (int64_t j = 0; j < kernel; ++j) conv.weight(j * out + o, c) = w[(c * out + o) * kernel + j];
  conv.bias = read_vector(weights, name + ".bias", out);
  conv.out_channels = out, conv.kernel = kernel, conv.stride = stride, conv.padding = padding;
  return conv;
}

Sequences ConvTranspose1d::operator()(const Sequences& x) const {
  if (x.channels() != weight.cols()) throw std::logic_error("ConvTranspose1d: input channels do not match the weights");
  const int64_t frames_out = output_frames(x.frames), out = out_channels;
  // Every input frame's contribution to each tap, then scattered to the frames they land on.
  Matrix taps(weight.rows(), x.values.cols());
  taps.noalias() = weight * x.values;
  Sequences y{Matrix(out, x.batch * frames_out), x.batch, frames_out};
  y.values.colwise() = bias;
  for (int64_t b = 0; b < x.batch; ++b)
    for (int64_t s = 0; s < x.frames; ++s)
      for (int64_t j = 0; j < kernel; ++j) {
        const int64_t t = s * stride - padding + j;
        if (t >= 0 && t < frames_out) y.values.col(b * frames_out + t) += taps.block(j * out, b * x.frames + s, out, 1);
      }
  return y;
}

BatchNorm BatchNorm::read(const ModelWeights& weights, const std::string& name, int64_t channels) {
  constexpr double kEps = 1e-5;  // torch::nn::BatchNorm1d's default, which gesturegen trains with
  const Vector gamma = read_vector(weights, name + ".weight", channels);
  const Vector beta = read_vector(weights, name + ".bias", channels);
  const Vector mean = read_vector(weights, name + ".running_mean", channels);
  const Vector var = read_vector(weights, name + ".running_var", channels);
  BatchNorm norm{Vector(channels), Vector(channels)};
  for (int64_t c = 0; c < channels; ++c) {
    const double scale = gamma[c] / std::sqrt(double(var[c]) + kEps);
    norm.scale[c] = float(scale);
    norm.shift[c] = float(beta[c] - mean[c] * scale);
  }
  return norm;
}

void BatchNorm::apply(Matrix& x) const {
  x = (x.array().colwise() * scale.array()).colwise() + shift.array();
}

LayerNorm LayerNorm::read(const ModelWeights& weights, const std::string& name, int64_t dims, double eps) {
  return {read_vector(weights, name + ".weight", dims), read_vector(weights, name + ".bias", dims), eps};
}

void LayerNorm::apply(Matrix& x) const {
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    auto column = x.col(c);
    const float mean = column.mean();
    const float variance = (column.array() - mean).square().mean();
    const float inverse = float(1.0 / std::sqrt(double(variance) + eps));
    column = ((column.array() - mean) * inverse * gamma.array() + beta.array()).matrix();
  }
}

void leaky_relu(Matrix& x, float negative_slope) {
  x = x.array().max(x.array() * negative_slope);  // slope < 1: the larger of x and slope · x
}

ConvNorm ConvNorm::read(const ModelWeights& weights, const std::string& name, int64_t in, int64_t out, int64_t stride) {
  return {Conv1d::read(weights, name + ".conv", in, out, 3, stride, 1), BatchNorm::read(weights, name + ".norm", out)};
}

Sequences ConvNorm::operator()(const Sequences& x) const {
  Sequences y = conv(x);
  norm.apply(y.values);
  leaky_relu(y.values, 0.2f);
  return y;
}

void gelu(Matrix& x) {
  // Eigen's float erf is a rational approximation evaluated on whole SIMD packets, within a few
  // ulp of std::erf; the scalar erf was an eighth of MiniLM's time on 60 s of speech.
  x.array() = 0.5f * x.array() * (1.f + (x.array() * float(M_SQRT1_2)).erf());
}

Sequences resample_frames(const Sequences& x, int64_t frames) {
  if (x.frames == frames) return x;
  Sequences y{Matrix(x.channels(), x.batch * frames), x.batch, frames};
  const float scale = float(x.frames) / float(frames);
  for (int64_t t = 0; t < frames; ++t) {
    // torch's source index for align_corners false: centres matched, clamped at the start.
    const float source = std::max(0.f, scale * (float(t) + 0.5f) - 0.5f);
    const int64_t first = int64_t(source);
    const int64_t second = first + (first < x.frames - 1 ? 1 : 0);
    const float weight = source - float(first);
    for (int64_t b = 0; b < x.batch; ++b)
      y.values.col(b * frames + t) =
          (1.f - weight) * x.values.col(b * x.frames + first) + weight * x.values.col(b * x.frames + second);
  }
  return y;
}

Sequences stack_channels(const Sequences& top, const Sequences& bottom) {
  if (top.batch != bottom.batch || top.frames != bottom.frames)
    throw std::logic_error("stack_channels: the sequences differ in batch or length");
  Sequences y{Matrix(top.channels() + bottom.channels(), top.values.cols()), top.batch, top.frames};
  y.values.topRows(top.channels()) = top.values;
  y.values.bottomRows(bottom.channels()) = bottom.values;
  return y;
}

}  // namespace gesturegen::runtime
