// The FLOP counter against FLOPs worked out by hand from the layer shapes (2 per multiply-add;
// biases and element-wise work are not counted).
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "core/bench/flop_counter.h"

using namespace gesturegen;

namespace {
double flops_of(const std::function<void()>& work) {
  torch::NoGradGuard no_grad;
  FlopCounter counter;
  work();
  return counter.flops();
}
}  // namespace

TEST(FlopCounter, LinearLayerIsTwiceBatchInOut) {
  torch::nn::Linear linear(10, 20);
  const auto x = torch::randn({3, 10});
  EXPECT_DOUBLE_EQ(flops_of([&] { linear(x); }), 2.0 * 3 * 10 * 20);
  // Over a sequence (3-D input) every position counts.
  const auto sequence = torch::randn({3, 7, 10});
  EXPECT_DOUBLE_EQ(flops_of([&] { linear(sequence); }), 2.0 * 3 * 7 * 10 * 20);
}

TEST(FlopCounter, StridedConv1dCountsItsOutputPositions) {
  torch::nn::Conv1d conv(torch::nn::Conv1dOptions(4, 6, 3).stride(2).padding(1));
  const auto x = torch::randn({2, 4, 9});
  const int64_t out_length = (9 + 2 - 2 - 1) / 2 + 1;  // 5
  ASSERT_EQ(conv(x).size(2), out_length);
  EXPECT_DOUBLE_EQ(flops_of([&] { conv(x); }), 2.0 * 2 * 6 * out_length * 4 * 3);
}

TEST(FlopCounter, Conv2dAndBatchedMatmul) {
  torch::nn::Conv2d conv(torch::nn::Conv2dOptions(1, 8, {5, 4}).stride({5, 2}));
  const auto image = torch::randn({2, 1, 10, 12});
  ASSERT_EQ(conv(image).sizes(), (std::vector<int64_t>{2, 8, 2, 5}));
  EXPECT_DOUBLE_EQ(flops_of([&] { conv(image); }), 2.0 * 2 * 8 * (2 * 5) * (1 * 5 * 4));
  const auto a = torch::randn({2, 3, 4}), b = torch::randn({2, 4, 5});
  EXPECT_DOUBLE_EQ(flops_of([&] { (void)torch::matmul(a, b); }), 2.0 * 2 * 3 * 4 * 5);
}

TEST(FlopCounter, CountsNothingOutsideItsLifetime) {
  torch::nn::Linear linear(10, 20);
  const auto x = torch::randn({3, 10});
  linear(x);
  EXPECT_DOUBLE_EQ(flops_of([] {}), 0.0);
}
