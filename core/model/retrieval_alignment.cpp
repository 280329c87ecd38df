#include "core/model/retrieval_alignment.h"

namespace gesturegen {

AlignedMotion align_by_words(const torch::Tensor& motion, const torch::Tensor& words,
                             const torch::Tensor& retrieved_words) {
  torch::NoGradGuard no_grad;
  const int64_t batch = motion.size(0), frames = motion.size(1);
  // Candidate shifts in tie-break order: 0, +1, −1, +2, −2, …
  std::vector<int64_t> shifts = {0};
  for (int64_t d = 1; d < frames; ++d) shifts.push_back(d), shifts.push_back(-d);
  const int64_t count = int64_t(shifts.size());
  auto shift = torch::tensor(shifts, torch::kInt64);                                  // S
  auto source = torch::arange(frames, torch::kInt64).unsqueeze(0) - shift.unsqueeze(1);  // S × T: t − Δ
  auto inside = source.ge(0) & source.lt(frames);
  auto clamped = source.clamp(0, frames - 1);
  // B × S × T: the retrieved word on frame t after shifting by Δ (pad outside its frames).
  auto moved = retrieved_words.index_select(1, clamped.reshape({-1})).reshape({batch, count, frames});
  moved = moved.masked_fill(inside.logical_not().unsqueeze(0), 0);
  auto equal = words.unsqueeze(1).eq(moved) & words.ne(0).unsqueeze(1);
  auto best = equal.sum(2).argmax(1);                                                  // first maximum
  AlignedMotion out;
  out.shift = shift.index_select(0, best);
  out.matched = equal.gather(1, best.view({batch, 1, 1}).expand({batch, 1, frames})).squeeze(1).to(motion.dtype());
  auto frame_of = clamped.index_select(0, best);                                       // B × T
  out.motion = motion.gather(1, frame_of.unsqueeze(2).expand({batch, frames, motion.size(2)}));
  return out;
}

}  // namespace gesturegen
