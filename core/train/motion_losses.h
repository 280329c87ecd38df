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
// The energy terms (docs/model.md "Energy and spread"): an L1-trained generator drifts towards the
// mean pose and a slower, smaller version of the data's strokes; these two compare statistics of
// the motion, not frames, so they do not pull towards the mean:
//   speed_matching_loss     mean over segments and bones of |mean_t ‖Δŷ‖ − mean_t ‖Δy‖|: each
//                           generated segment's bones move as fast as the target segment's,
//                           wherever the strokes fall. ‖Δ‖ is √(Δ² + ε²) as above: a nearly
//                           still bone is pushed hard (gradient ~Δ/ε), an exactly still one not
//                           at all (no direction to push in)
//   spread_matching_loss    mean over the 27 coordinates of |σ(ŷ) − σ(y)|, σ over the batch's
//                           segments and frames together: the range of poses across the batch
//                           (one pose with small flicks has a small σ) is the data's
#include <torch/torch.h>

namespace gesturegen {

torch::Tensor velocity_l1(const torch::Tensor& generated, const torch::Tensor& target);
torch::Tensor acceleration_l1(const torch::Tensor& generated, const torch::Tensor& target);
torch::Tensor velocity_reversal_loss(const torch::Tensor& generated, const torch::Tensor& target);
torch::Tensor speed_matching_loss(const torch::Tensor& generated, const torch::Tensor& target);
torch::Tensor spread_matching_loss(const torch::Tensor& generated, const torch::Tensor& target);

}  // namespace gesturegen
