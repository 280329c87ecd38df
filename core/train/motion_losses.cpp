#include "core/train/motion_losses.h"

namespace gesturegen {

namespace {

// ε² in the cosine's denominator: ε = 1e-4 dir-vec units per frame (≈ 0.006° of a bone per
// frame) keeps the gradient of a nearly still bone bounded (~1/ε).
constexpr double kCosineFloor = 1e-8;

torch::Tensor difference(const torch::Tensor& y) { return y.narrow(1, 1, y.size(1) - 1) - y.narrow(1, 0, y.size(1) - 1); }

// B × (T − 2) × 9: cosine between consecutive bone velocities.
torch::Tensor consecutive_cosines(const torch::Tensor& poses) {
  auto v = difference(poses).reshape({poses.size(0), poses.size(1) - 1, -1, 3});
  auto a = v.narrow(1, 1, v.size(1) - 1), b = v.narrow(1, 0, v.size(1) - 1);
  return (a * b).sum(3) / (a.norm(2, 3) * b.norm(2, 3) + kCosineFloor);
}

// B × 9: each bone's mean speed (dir-vec units per frame) over the segment's frames.
torch::Tensor mean_bone_speeds(const torch::Tensor& poses) {
  auto v = difference(poses).reshape({poses.size(0), poses.size(1) - 1, -1, 3});
  // The norm's gradient at an exactly still bone is undefined; ε² keeps it finite, as above.
  return (v.pow(2).sum(3) + kCosineFloor).sqrt().mean(1);
}

}  // namespace

torch::Tensor velocity_l1(const torch::Tensor& generated, const torch::Tensor& target) {
  return torch::l1_loss(difference(generated), difference(target));
}

torch::Tensor acceleration_l1(const torch::Tensor& generated, const torch::Tensor& target) {
  return torch::l1_loss(difference(difference(generated)), difference(difference(target)));
}

torch::Tensor velocity_reversal_loss(const torch::Tensor& generated, const torch::Tensor& target) {
  torch::Tensor keeps;
  {
    torch::NoGradGuard no_grad;
    keeps = consecutive_cosines(target).ge(0).to(generated.dtype());
  }
  return (torch::relu(-consecutive_cosines(generated)) * keeps).sum() / keeps.sum().clamp_min(1.0);
}

torch::Tensor speed_matching_loss(const torch::Tensor& generated, const torch::Tensor& target) {
  torch::Tensor wanted;
  {
    torch::NoGradGuard no_grad;
    wanted = mean_bone_speeds(target);
  }
  return torch::l1_loss(mean_bone_speeds(generated), wanted);
}

torch::Tensor spread_matching_loss(const torch::Tensor& generated, const torch::Tensor& target) {
  const auto coordinates = generated.size(2);
  torch::Tensor wanted;
  {
    torch::NoGradGuard no_grad;
    wanted = target.reshape({-1, coordinates}).std(0);
  }
  return torch::l1_loss(generated.reshape({-1, coordinates}).std(0), wanted);
}

}  // namespace gesturegen
