#pragma once
// WHEN the retrieved gesture happens (docs/model.md "Retrieved motion, aligned by the words").
// The dictionary's value V_{n1} is the pose autoencoder's latent of a whole 34-frame segment of
// another clip; its motion has that segment's timing, not the timing of the segment being
// generated. Both segments carry their words, one hashed word token per frame, and the entry was
// retrieved because its words resemble these. So the decoded motion is shifted in time by the
// whole number of frames Δ that puts the most equal (non-pad) words on the same frames:
//   Δ* = argmax_Δ #{t : w_t ≠ pad, w_t = w'_{t−Δ}},  |Δ| ≤ 33, ties → the smallest |Δ| (0 first,
//        then +1, −1, +2, −2, …); no shared word → Δ* = 0;
//   aligned_t = M_{clamp(t − Δ*, 0, 33)}  (the first or last retrieved frame held beyond its ends);
//   matched_t = 1 where w_t ≠ pad and w_t = w'_{t−Δ*}, else 0.
// Frames are 15 fps pose frames; motion is mean-subtracted dir-vecs (dataset frame).
#include <torch/torch.h>

namespace gesturegen {

struct AlignedMotion {
  torch::Tensor motion;   // B × T × 27, the retrieved motion moved by Δ*
  torch::Tensor matched;  // B × T float, 1 on frames whose word the retrieved segment says then
  torch::Tensor shift;    // B int64, Δ* (positive: the retrieved motion moves later)
};

// motion: B × T × D; words, retrieved_words: B × T int64 word tokens (0 = pad).
AlignedMotion align_by_words(const torch::Tensor& motion, const torch::Tensor& words,
                             const torch::Tensor& retrieved_words);

}  // namespace gesturegen
