#pragma once
// A word as an integer token for models that read the words one by one (the Seq2Seq and
// Trimodal baselines' word embeddings). Hashing instead of a vocabulary means a model trained
// on one corpus reads any transcript: no out-of-vocabulary words, nothing to ship beside it.
//   token("")  = 0 (the pad, a frame in silence)
//   token(w)   = 1 + (fold(fnv1a_64(lower_case(w))) mod (kWordTokenCount − 1))
// with fold(h) = (h >> 32) XOR (h & 0xFFFFFFFF), as the text featuriser folds its hashes.
// Changing the rule or the count changes every trained embedding.
#include <cstdint>
#include <string_view>

namespace gesturegen {

constexpr int64_t kWordTokenCount = 8192;

int64_t word_token(std::string_view word);

}  // namespace gesturegen
