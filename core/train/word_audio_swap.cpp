#include "core/train/word_audio_swap.h"

namespace gesturegen {

torch::Tensor swapped_mel_frames(const torch::Tensor& word_tokens, const torch::Tensor& word_draws, int64_t mel_frames) {
  const int64_t frames = word_tokens.size(1);
  // Run index of each frame: how many times the token changed before it, so frame t of a
  // segment takes the draw of the word it belongs to.
  const auto changed = word_tokens.slice(1, 1).ne(word_tokens.slice(1, 0, frames - 1)).to(torch::kInt64);
  const auto run = torch::cat({torch::zeros({word_tokens.size(0), 1}, torch::kInt64), changed.cumsum(1)}, 1);
  const auto frame_swapped = word_draws.gather(1, run).logical_and(word_tokens.ne(0));  // B × T
  // Mel frame m covers the same share of the segment as pose frame m·T/M (both grids start at
  // the segment's first sample).
  const auto pose_frame = (torch::arange(mel_frames, torch::kInt64) * frames).div(mel_frames, "floor");
  return frame_swapped.index_select(1, pose_frame.clamp_max(frames - 1));
}

torch::Tensor swap_word_audio(const torch::Tensor& log_mel, const torch::Tensor& word_tokens, double probability) {
  if (probability <= 0 || log_mel.size(0) < 2) return log_mel;
  const auto draws = torch::bernoulli(torch::full(word_tokens.sizes(), probability)).to(torch::kBool);
  const auto swapped = swapped_mel_frames(word_tokens.cpu(), draws, log_mel.size(2)).to(log_mel.device());
  return torch::where(swapped.unsqueeze(1), log_mel.roll(1, 0), log_mel);
}

}  // namespace gesturegen
