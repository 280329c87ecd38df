#pragma once
// What the ranks of a data-parallel run check and share at the end of every epoch
// (data_parallel.h): that they still hold one network and one dictionary, and the dictionary
// reads each made of its own shard.
#include <string>

#include <nlohmann/json.hpp>

#include "core/model/gesture_network.h"
#include "core/train/data_parallel.h"

namespace gesturegen {

// Compares a fingerprint of every weight and buffer, and one of the dictionary's memory, across
// the ranks. Returns {"world", "weights_fingerprint", "dictionary_fingerprint"} for the log when
// all ranks agree; throws std::runtime_error naming the first rank that differs from rank 0 and
// `when` otherwise (every rank throws alike).
nlohmann::json check_ranks_agree(DataParallelGroup& group, GestureNetwork& network, const std::string& when);

// Throws std::runtime_error on every rank unless `value` is the same on all of them; the message
// names `what` and the first rank that differs from rank 0 (a dataset of another size, a
// checkpoint at another step).
void require_same_on_every_rank(DataParallelGroup& group, int64_t value, const std::string& what);

// The read-side counts (lookups, answers, triplet terms) come from each rank's own shard: sums
// them over the ranks. The update-side counts are whole-batch on every rank already.
void sum_lookup_counts_over_ranks(DataParallelGroup& group, RetrievalStats& stats);

}  // namespace gesturegen
