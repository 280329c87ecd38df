#include "core/train/rank_agreement.h"

#include <cstdio>

#include "core/model_files/checkpoint.h"

namespace gesturegen {

namespace {

std::string hex(uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

// Every rank's value and the first rank whose value differs from rank 0's (0: none does).
std::pair<std::vector<int64_t>, size_t> gathered_with_first_difference(DataParallelGroup& group, int64_t value) {
  std::vector<int64_t> all = group.gather_values(value);
  for (size_t r = 1; r < all.size(); ++r)
    if (all[r] != all[0]) return {std::move(all), r};
  return {std::move(all), 0};
}

// The same fingerprint on every rank, or the error every rank throws.
uint64_t agreed_fingerprint(DataParallelGroup& group, uint64_t local, const char* what, const std::string& when) {
  const auto [all, r] = gathered_with_first_difference(group, static_cast<int64_t>(local));
  if (r != 0)
    throw std::runtime_error("data-parallel training: rank " + std::to_string(r) + "'s " + what +
                             " differ from rank 0's " + when + " (fingerprints " + hex(uint64_t(all[r])) + " and " +
                             hex(uint64_t(all[0])) + "); the ranks must start from the same config, dataset and checkpoint");
  return local;
}

}  // namespace

void require_same_on_every_rank(DataParallelGroup& group, int64_t value, const std::string& what) {
  const auto [all, r] = gathered_with_first_difference(group, value);
  if (r != 0)
    throw std::runtime_error("data-parallel training: rank " + std::to_string(r) + "'s " + what + " is " +
                             std::to_string(all[r]) + " but rank 0's is " + std::to_string(all[0]) +
                             "; every rank must read the same dataset and checkpoint");
}

nlohmann::json check_ranks_agree(DataParallelGroup& group, GestureNetwork& network, const std::string& when) {
  std::vector<torch::Tensor> weights;
  for (const auto& [name, tensor] : network_tensors(network)) weights.push_back(tensor);
  nlohmann::json agreement = {{"world", group.world()},
                              {"weights_fingerprint", hex(agreed_fingerprint(group, bytes_fingerprint(weights), "weights", when))}};
  if (auto& dictionary = network->dictionary()) {
    const uint64_t memory = bytes_fingerprint({dictionary->keys(), dictionary->values(), dictionary->ages(),
                                               dictionary->slot_segment(), dictionary->slot_clip(), dictionary->slot_words()});
    agreement["dictionary_fingerprint"] = hex(agreed_fingerprint(group, memory, "dictionary memory", when));
  }
  return agreement;
}

void sum_lookup_counts_over_ranks(DataParallelGroup& group, RetrievalStats& stats) {
  torch::Tensor counts = torch::tensor({stats.lookups, stats.answered_unwritten, stats.answered_own_clip,
                                        stats.triplet_candidates, stats.triplet_fired}, torch::kInt64);
  group.sum_in_place(counts);
  const auto* c = counts.data_ptr<int64_t>();
  stats.lookups = c[0], stats.answered_unwritten = c[1], stats.answered_own_clip = c[2];
  stats.triplet_candidates = c[3], stats.triplet_fired = c[4];
}

}  // namespace gesturegen
