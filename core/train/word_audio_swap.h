#pragma once
// A training augmentation that makes the decoder read a word's meaning from its text, not from
// its sound (docs/model.md "Hearing a word is not knowing it"). On speech a model was trained on,
// the sound of "big" says "big" as well as its text does, and the generator learns to lean on the
// sound; a synonym it never heard ("gigantic") then sounds like none of the gesture words, and
// word retrieval, which gives the synonym the text feature of "big", cannot make up for it.
//
// swap_word_audio: each spoken word of each segment (a run of equal non-zero word_tokens), with
// the given probability, has its log-Mel frames replaced by the same frames of the next segment
// in the batch (rolled by one), so at that word the generator hears some other sound while its
// text, word features and target motion stay the segment's own. Pauses (token 0) keep their
// audio. The draws come from libtorch's global generator, so a seeded run stays reproducible;
// with probability 0 nothing is drawn (a config without the augmentation trains as before).
#include <torch/torch.h>

namespace gesturegen {

// log_mel: B × mels × M; word_tokens: B × T int64 (T pose frames spanning the same time as the M
// mel frames). Returns the new log-Mel; the input is not changed.
torch::Tensor swap_word_audio(const torch::Tensor& log_mel, const torch::Tensor& word_tokens, double probability);

// Which mel frames lie in a swapped word: B × M bool, from the per-word draws (B × T bool, one
// draw per run index). Split out so a test can give the draws.
torch::Tensor swapped_mel_frames(const torch::Tensor& word_tokens, const torch::Tensor& word_draws, int64_t mel_frames);

}  // namespace gesturegen
