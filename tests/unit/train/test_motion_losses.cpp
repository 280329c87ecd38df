// The generator's smoothness terms (core/train/motion_losses.h) on hand-made trajectories.
#include <functional>

#include <gtest/gtest.h>

#include "core/train/motion_losses.h"

using namespace gesturegen;

namespace {
// One segment, every bone moving along x by `step(t)` per frame.
torch::Tensor trajectory(int frames, const std::function<float(int)>& step) {
  auto y = torch::zeros({1, frames, 27});
  float x = 0;
  for (int t = 0; t < frames; ++t) {
    for (int b = 0; b < 9; ++b) y[0][t][3 * b] = x;
    x += step(t);
  }
  return y;
}
}  // namespace

TEST(MotionLosses, VelocityAndAccelerationL1FollowTheirDefinitions) {
  const auto straight = trajectory(10, [](int) { return 0.01f; });
  const auto speeding = trajectory(10, [](int t) { return 0.01f * float(t + 1); });
  // Δ: 0.01 everywhere vs 0.01 (t + 1) on x only: mean over 9 frames × 27 of |0.01 t| on x.
  double expected_velocity = 0;
  for (int t = 0; t < 9; ++t) expected_velocity += 0.01 * t * 9;
  expected_velocity /= 9.0 * 27.0;
  EXPECT_NEAR(velocity_l1(speeding, straight).item<double>(), expected_velocity, 1e-6);
  // Δ² of speeding is 0.01 on x, of straight 0: mean 0.01 · 9 / 27.
  EXPECT_NEAR(acceleration_l1(speeding, straight).item<double>(), 0.01 * 9.0 / 27.0, 1e-6);
  EXPECT_NEAR(acceleration_l1(straight, straight).item<double>(), 0.0, 1e-9);
}

TEST(MotionLosses, ReversalTermCountsDirectionFlipsWhateverTheirSize) {
  const auto smooth = trajectory(12, [](int) { return 0.02f; });
  const auto tiny_zigzag = trajectory(12, [](int t) { return t % 2 ? 1e-3f : -1e-3f; });
  const auto big_zigzag = trajectory(12, [](int t) { return t % 2 ? 0.1f : -0.1f; });
  // Every consecutive pair reverses (cos = −1): the term is 1 against a smooth target, for a
  // tiny zig-zag as for a big one — the L1 terms see a hundredfold difference.
  EXPECT_NEAR(velocity_reversal_loss(tiny_zigzag, smooth).item<double>(), 1.0, 2e-2);  // ε² floor: 0.99
  EXPECT_NEAR(velocity_reversal_loss(big_zigzag, smooth).item<double>(), 1.0, 1e-5);  // float32 sums
  EXPECT_NEAR(velocity_reversal_loss(smooth, smooth).item<double>(), 0.0, 1e-9);
  EXPECT_GT(acceleration_l1(big_zigzag, smooth).item<double>(), 50 * acceleration_l1(tiny_zigzag, smooth).item<double>());
  // Where the data reverses itself, a generated reversal is not penalised.
  EXPECT_NEAR(velocity_reversal_loss(big_zigzag, tiny_zigzag).item<double>(), 0.0, 1e-9);
  // It has a gradient that points towards keeping the direction.
  auto g = tiny_zigzag.clone().requires_grad_(true);
  velocity_reversal_loss(g, smooth).backward();
  EXPECT_GT(g.grad().abs().sum().item<double>(), 0.0);
  EXPECT_FALSE(torch::isnan(g.grad()).any().item<bool>());
}

TEST(MotionLosses, AStillBoneHasNoDirectionAndNoNaN) {
  auto still = torch::zeros({1, 8, 27}, torch::requires_grad());
  const auto loss = velocity_reversal_loss(still, trajectory(8, [](int) { return 0.01f; }));
  EXPECT_EQ(loss.item<double>(), 0.0);
  loss.backward();
  EXPECT_FALSE(torch::isnan(still.grad()).any().item<bool>());
}
