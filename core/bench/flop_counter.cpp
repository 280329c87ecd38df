#include "core/bench/flop_counter.h"

#include <cstring>

#include <torch/torch.h>

namespace gesturegen {

namespace {

thread_local double counted_flops = 0;

double product(c10::IntArrayRef values, size_t from = 0) {
  double p = 1;
  for (size_t i = from; i < values.size(); ++i) p *= double(values[i]);
  return p;
}

// aten::convolution(input, weight, bias, stride, padding, dilation, transposed, output_padding, groups)
double convolution_flops(c10::ArrayRef<const c10::IValue> in) {
  if (in.size() < 9 || !in[0].isTensor() || !in[1].isTensor()) return 0;
  const auto input = in[0].toTensor().sizes(), weight = in[1].toTensor().sizes();
  const auto stride = in[3].toIntVector(), padding = in[4].toIntVector(), dilation = in[5].toIntVector();
  const bool transposed = in[6].toBool();
  const size_t spatial = input.size() - 2;
  double output_positions = 1;
  for (size_t d = 0; d < spatial; ++d) {
    const int64_t length = input[2 + d], kernel = weight[2 + d];
    const int64_t s = stride.size() > d ? stride[d] : stride[0], p = padding.size() > d ? padding[d] : padding[0];
    const int64_t dl = dilation.size() > d ? dilation[d] : dilation[0];
    output_positions *= transposed ? double((length - 1) * s - 2 * p + dl * (kernel - 1) + 1)
                                   : double((length + 2 * p - dl * (kernel - 1) - 1) / s + 1);
  }
  // Every output element is a dot product over (in_channels / groups) × kernel inputs; a
  // transposed conv does the same work seen from its input side.
  const double out_channels = transposed ? double(weight[1] * in[8].toInt()) : double(weight[0]);
  const double per_output = transposed ? double(weight[0]) / double(in[8].toInt()) * product(weight, 2)
                                       : product(weight, 1);
  return 2.0 * double(input[0]) * out_channels * output_positions * per_output;
}

double matrix_flops(const char* name, c10::ArrayRef<const c10::IValue> in) {
  auto sizes = [&](size_t i) { return in[i].toTensor().sizes(); };
  if (!std::strcmp(name, "aten::mm") && in.size() >= 2) return 2.0 * product(sizes(0)) * double(sizes(1)[1]);
  if (!std::strcmp(name, "aten::addmm") && in.size() >= 3) return 2.0 * product(sizes(1)) * double(sizes(2)[1]);
  if (!std::strcmp(name, "aten::bmm") && in.size() >= 2) return 2.0 * product(sizes(0)) * double(sizes(1)[2]);
  if (!std::strcmp(name, "aten::baddbmm") && in.size() >= 3) return 2.0 * product(sizes(1)) * double(sizes(2)[2]);
  return 0;
}

std::unique_ptr<at::ObserverContext> count(const at::RecordFunction& fn) {
  const char* name = fn.name();
  if (!std::strcmp(name, "aten::convolution")) counted_flops += convolution_flops(fn.inputs());
  else if (!std::strncmp(name, "aten::", 6)) counted_flops += matrix_flops(name, fn.inputs());
  return nullptr;
}

}  // namespace

FlopCounter::FlopCounter() {
  counted_flops = 0;
  handle_ = at::addThreadLocalCallback(
      at::RecordFunctionCallback(count).needsInputs(true).scopes({at::RecordScope::FUNCTION}));
}

FlopCounter::~FlopCounter() { at::removeCallback(handle_); }

double FlopCounter::flops() const { return counted_flops; }

}  // namespace gesturegen
