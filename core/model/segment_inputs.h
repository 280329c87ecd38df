#pragma once
// What every model family sees of one batch of 34-frame segments (DESIGN §4–5). The memory-
// network generator reads log_mel, text_feature and the seed; the baselines read the same
// front end plus what their papers feed them (word tokens, the raw waveform, the speaker).
// Training, validation, evaluation and long-form generation all fill this one struct.
#include <functional>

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
  torch::Tensor word_features; // B × 34 × 384: the text feature of each frame's word, zeros at
                               // pads (generator.word_feature_dims > 0; frame_word_features.h);
                               // undefined reads as zeros (no word spoken)
  torch::Tensor gesture_track; // B × 34 × 28 with gesture_memory.enabled: the placed gesture track as
                               // the decoder reads it (core/gesture_memory/gesture_track.h
                               // write_generator_track); undefined reads as zeros (no track)
  // The dictionary's read (memory GAN only; both may stay undefined):
  torch::Tensor reader_clip;   // B int64: slots written by this dataset clip rank last (the
                               // trainer's reads, so no segment retrieves its own clip's motion);
                               // −1 or undefined: no slot is excluded (evaluation, generation)
  torch::Tensor value_override;  // B × latent: given to the generator INSTEAD of the retrieved
                                 // V_{n1} (evaluate --memory shuffled|zeroed)
  torch::Tensor value_words_override;  // B × 34 int64: the words that come with value_override
                                       // (undefined: none, so no frame matches)
};

// The same inputs with `change` applied to every defined tensor (undefined ones stay so): one
// rank's rows, or the inputs on another device.
SegmentInputs with_each_tensor(const SegmentInputs& inputs, const std::function<torch::Tensor(const torch::Tensor&)>& change);
// The device of the first defined tensor (CPU when none is).
torch::Device device_of(const SegmentInputs& inputs);

}  // namespace gesturegen
