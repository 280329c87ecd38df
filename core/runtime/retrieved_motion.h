#pragma once
// The retrieved value's motion moved to where its words are spoken here, the decoder's retrieved
// input (generator.retrieved_motion): core/model/retrieval_alignment.h's rule for the runtime.
//   Δ* = argmax_Δ #{t : w_t ≠ pad, w_t = w'_{t−Δ}}, |Δ| ≤ 33, ties → 0, +1, −1, +2, … first;
//   aligned_t = M_{clamp(t − Δ*, 0, 33)}; matched_t = 1 where the words agree after the shift.
#include <cstdint>
#include <vector>

#include "core/runtime/sequence_layers.h"

namespace gesturegen::runtime {

// motion: D × (batch · T); words, retrieved_words: batch · T word tokens (0 = pad).
// Returns (D + 1) × (batch · T): the moved motion, then the matched flag.
Sequences aligned_retrieved_motion(const Sequences& motion, const std::vector<int64_t>& words,
                                   const std::vector<int64_t>& retrieved_words);

}  // namespace gesturegen::runtime
