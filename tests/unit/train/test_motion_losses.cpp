// The generator's smoothness terms (core/train/motion_losses.h) on hand-made trajectories.
#include <cmath>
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

TEST(MotionLosses, SpeedTermComparesEachSegmentsMeanBoneSpeedWhereverTheStrokesFall) {
  const auto fast = trajectory(10, [](int) { return 0.1f; });
  const auto slow = trajectory(10, [](int) { return 0.03f; });
  // Every bone moves along x only: mean speed √(0.1² + ε²) vs √(0.03² + ε²), ε = 1e-4.
  const double expected = std::sqrt(0.01 + 1e-8) - std::sqrt(0.0009 + 1e-8);
  EXPECT_NEAR(speed_matching_loss(slow, fast).item<double>(), expected, 1e-6);
  // The same distance covered early or late, in strokes of another shape: the same mean speed,
  // so nothing to pay (the L1 terms say where; this one says how much).
  const auto early = trajectory(10, [](int t) { return t < 3 ? 0.2f : 0.0f; });
  const auto late = trajectory(10, [](int t) { return t >= 6 ? 0.2f : 0.0f; });
  EXPECT_NEAR(speed_matching_loss(early, late).item<double>(), 0.0, 1e-6);
  // A nearly still generated segment gets a finite gradient, and a step down it moves faster
  // (closer to the target's speed). An exactly still one gets none: ‖Δ‖ has no direction there.
  auto creeping = trajectory(10, [](int) { return 1e-3f; }).requires_grad_();
  const auto before = speed_matching_loss(creeping, fast);
  before.backward();
  EXPECT_TRUE(torch::isfinite(creeping.grad()).all().item<bool>());
  const auto stepped = (creeping - 0.5 * creeping.grad()).detach();
  EXPECT_LT(speed_matching_loss(stepped, fast).item<double>(), before.item<double>() - 1e-3);
}

TEST(MotionLosses, SpreadTermComparesThePosesRangeNotTheirMean) {
  // Coordinate 0 alternates −1, 1 over 2 segments × 2 frames: σ (unbiased, n = 4) = √(4/3).
  auto wide = torch::zeros({2, 2, 27});
  wide[0][0][0] = -1, wide[0][1][0] = 1, wide[1][0][0] = -1, wide[1][1][0] = 1;
  const double sigma = std::sqrt(4.0 / 3.0);
  // Half the range on that coordinate: |σ/2 − σ| over 27 coordinates.
  EXPECT_NEAR(spread_matching_loss(wide * 0.5, wide).item<double>(), sigma / 2 / 27, 1e-6);
  // A pose shifted as a whole keeps its range: the spread term leaves the mean to L1.
  EXPECT_NEAR(spread_matching_loss(wide + 0.3, wide).item<double>(), 0.0, 1e-6);
  EXPECT_NEAR(spread_matching_loss(wide, wide).item<double>(), 0.0, 1e-9);
}
