#pragma once
// What the runtime's networks read of a batch of 34-frame segments: core/model/segment_inputs.h
// without libtorch, in the runtime's layout (sequence_layers.h: one column per frame, samples
// side by side). Long-form generation fills it; each network reads what its family reads.
#include <cstdint>
#include <vector>

#include "core/runtime/sequence_layers.h"

namespace gesturegen::runtime {

struct SegmentBatch {
  int64_t batch = 0;
  Sequences log_mel;             // 128 mels × (batch · 70 mel frames), dB (≤ 0)
  Matrix text_feature;           // 384 × batch: each segment's text feature (its words')
  std::vector<int64_t> word_tokens;  // batch · 34, word_token() of each frame's word (0 = pad)
  Matrix audio;                  // samples × batch: raw 16 kHz speech covering each segment
  std::vector<int64_t> speaker;  // batch: the speaker index; −1 = unknown (generation)
  Sequences seed;                // 27 × (batch · seed frames), mean-subtracted dir-vecs (zeros without)
  Vector seed_mask;              // batch: 1 = seed given, 0 = none
  Sequences word_features;       // 384 × (batch · 34): each frame's word feature; empty reads as zeros
  Sequences gesture_track;       // 28 × (batch · 34): the placed gesture track; empty reads as zeros
};

}  // namespace gesturegen::runtime
