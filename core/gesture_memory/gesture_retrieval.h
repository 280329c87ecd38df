#pragma once
// Finding a spoken word's entries in the gesture memory: the entries whose keys (unit 384-d
// MiniLM features of their words in context, text_featuriser.h words_in_context) are most
// similar to the word's own feature, by cosine. Exact search over all keys (one matrix product
// per block of queries); docs/model.md gives its cost at TED size.
#include <cstdint>
#include <vector>

namespace gesturegen {

struct GestureKeys {
  const float* keys = nullptr;     // count × 384, unit rows
  const int32_t* clips = nullptr;  // count: the training clip each entry was said in
  int64_t count = 0;
};

struct RetrievedEntry {
  int64_t entry = -1;  // −1: none
  float similarity = 0;
};

// For each of the query_count queries (row-major × 384), its k most similar entries, most similar
// first (ties: the lower entry index), leaving out those said in excluded_clips[q] (the
// leave-one-out rule of training; −1 leaves none out; empty: −1 for every query). Fewer than k
// when fewer entries remain. A zero query finds entries at similarity 0.
std::vector<std::vector<RetrievedEntry>> nearest_entries(const GestureKeys& memory, const float* queries,
                                                         int64_t query_count, const std::vector<int32_t>& excluded_clips,
                                                         int k);

}  // namespace gesturegen
