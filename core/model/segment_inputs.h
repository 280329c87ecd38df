#pragma once
// What every model family sees of one batch of 34-frame segments (DESIGN §4–5). The memory-
// network generator reads log_mel, text_feature and the seed; the baselines read the same
// front end plus what their papers feed them (word tokens, the raw waveform, the speaker).
// Training, validation, evaluation and long-form generation all fill this one struct.
#include <torch/torch.h>

namespace gesturegen {

struct SegmentInputs {
  torch::Tensor log_mel;       // B × 128 × 70, dB (≤ 0)
  torch::Tensor text_feature;  // B × 384, HashedTextFeaturiser of the segment's words
  torch::Tensor word_tokens;   // B × 34 int64, word_token() of each frame's word (0 = pad)
  torch::Tensor audio;         // B × samples, raw 16 kHz speech covering the segment
  torch::Tensor speaker;       // B int64, the dataset's speaker index; −1 = unknown (generation)
  torch::Tensor seed;          // B × l_seed × 27, mean-subtracted dir-vecs (zeros without a seed)
  torch::Tensor seed_mask;     // B float: 1 = seed given, 0 = none
};

}  // namespace gesturegen
