#pragma once
// Counts the floating-point operations of the matrix work torch runs on this thread while a
// FlopCounter lives, from ATen's RecordFunction callbacks (their arguments carry the shapes,
// strides and paddings): aten::convolution (any rank, groups), aten::mm / addmm / bmm /
// baddbmm. One multiply-add is 2 FLOPs. Element-wise work (activations, norms, softmax) is not
// counted, so "achieved GFLOP/s" is the rate of the GEMM-shaped work, comparable to a GEMM
// benchmark. Composite ops (linear, matmul, conv1d) are counted once, at the op above.
#include <cstdint>

#include <ATen/record_function.h>

namespace gesturegen {

class FlopCounter {
 public:
  FlopCounter();
  ~FlopCounter();
  FlopCounter(const FlopCounter&) = delete;
  FlopCounter& operator=(const FlopCounter&) = delete;

  double flops() const;

 private:
  at::CallbackHandle handle_;
};

}  // namespace gesturegen
