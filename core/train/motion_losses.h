#pragma once
// The generator's smoothness terms (docs/model.md "Smooth motion"), on B × T × 27 poses
// (mean-subtracted dir-vecs, dataset frame; T frames at 15 fps), generated against the target:
//   velocity_l1             mean |Δŷ − Δy|           Δ: frame-to-frame difference
//   acceleration_l1         mean |Δ²ŷ − Δ²y|
//   velocity_reversal_loss  mean relu(−cos(Δŷ_t, Δŷ_{t−1})) per bone (9 bones of 3), over the
//                           (frame, bone) pairs where the target's own velocity keeps its
//                           direction (cos(Δy_t, Δy_{t−1}) ≥ 0). The jitter ratio (e_absdiv at
//                           90°) counts a reversal whatever its size; the L1 terms weigh errors
//                           by size, so they cannot remove tiny reversals of bones that barely
//                           move. This term sees the direction only. A velocity of exactly 0 has
//                           no direction and counts as no reversal, as in e_absdiv; the cosine has
//                           ε² = 1e-8 in its denominator (ε = 1e-4 per frame), so the gradient of
//                           a nearly still bone stays bounded.
#include <torch/torch.h>

namespace gesturegen {

torch::Tensor velocity_l1(const torch::Tensor& generated, const torch::Tensor& target);
torch::Tensor acceleration_l1(const torch::Tensor& generated, const torch::Tensor& target);
torch::Tensor velocity_reversal_loss(const torch::Tensor& generated, const torch::Tensor& target);

}  // namespace gesturegen
