#include "core/runtime/dictionary_memory.h"

#include <algorithm>
#include <numeric>

#include "core/data/dataset.h"
#include "core/model/dictionary_slots.h"

namespace gesturegen::runtime {

namespace {
// A cosine lies in [−1, 1]: subtracting 4 puts every never-written slot after every written one
// (the torch network's kUnwrittenOffset).
constexpr float kUnwrittenOffset = 4.0f;
}  // namespace

DictionaryMemory::DictionaryMemory(const ModelWeights& weights, const DictionaryConfig& config, int64_t text_dims,
                                   int64_t value_dims)
    : top_k_(config.top_k) {
  const int64_t slots = config.memory_size;
  query_encoder_ = Linear::read(weights, "query_encoder", text_dims, config.key_dims);
  // Slot-major in the file: each slot's key (value) is one column here.
  keys_ = Eigen::Map<const Matrix>(weights.float_data("keys", {slots, config.key_dims}), config.key_dims, slots);
  values_ = Eigen::Map<const Matrix>(weights.float_data("values", {slots, value_dims}), value_dims, slots);
  // A model file from before slots recorded their writer and words: every slot was written (by
  // an unknown clip, with unknown words), so every slot may answer, as it did then.
  unwritten_penalty_ = Vector::Zero(slots);
  if (weights.contains("slot_clip")) {
    const auto& clips = weights.whole_numbers("slot_clip", {slots}).values;
    for (int64_t s = 0; s < slots; ++s) unwritten_penalty_[s] = clips[size_t(s)] == kNeverWritten ? kUnwrittenOffset : 0.f;
  }
  slot_words_ = weights.contains("slot_words") ? weights.whole_numbers("slot_words", {slots, kSegmentFrames}).values
                                               : std::vector<int64_t>(size_t(slots * kSegmentFrames), 0);
}

MemoryRead DictionaryMemory::read(const Matrix& text_features) const {
  Matrix queries = query_encoder_(text_features);
  for (Eigen::Index q = 0; q < queries.cols(); ++q) queries.col(q) /= std::max(queries.col(q).norm(), 1e-12f);
  Matrix cosines(keys_.cols(), queries.cols());
  cosines.noalias() = keys_.transpose() * queries;
  const int64_t k = std::min<int64_t>(top_k_, keys_.cols());
  MemoryRead read;
  read.values.resize(values_.rows(), queries.cols());
  std::vector<int64_t> order(size_t(keys_.cols()));
  for (Eigen::Index q = 0; q < queries.cols(); ++q) {
    const Vector ranking = cosines.col(q) - unwritten_penalty_;
    std::iota(order.begin(), order.end(), 0);
    // Ties go to the lower slot, so a read is the same whatever the sort does with equal keys.
    std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int64_t a, int64_t b) {
      return ranking[a] > ranking[b] || (ranking[a] == ranking[b] && a < b);
    });
    read.neighbours.emplace_back(order.begin(), order.begin() + k);
    auto& sims = read.similarities.emplace_back();
    for (int64_t i = 0; i < k; ++i) sims.push_back(cosines(order[size_t(i)], q));
    const int64_t first = order[0];
    read.values.col(q) = values_.col(first);
    read.words.insert(read.words.end(), slot_words_.begin() + first * kSegmentFrames,
                      slot_words_.begin() + (first + 1) * kSegmentFrames);
  }
  return read;
}

}  // namespace gesturegen::runtime
