#include "core/gesture_memory/gesture_retrieval.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "core/text/text_featuriser.h"

namespace gesturegen {

std::vector<std::vector<RetrievedEntry>> nearest_entries(const GestureKeys& memory, const float* queries,
                                                         int64_t query_count, const std::vector<int32_t>& excluded_clips,
                                                         int k) {
  if (!excluded_clips.empty() && int64_t(excluded_clips.size()) != query_count)
    throw std::invalid_argument("nearest_entries: " + std::to_string(excluded_clips.size()) + " excluded clips for " +
                                std::to_string(query_count) + " queries");
  using Rows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const Rows> keys(memory.keys, memory.count, kTextFeatureDims);
  std::vector<std::vector<RetrievedEntry>> found(static_cast<size_t>(query_count));
  constexpr int64_t kBlock = 256;  // queries per product: 256 × count floats at a time
  std::vector<int64_t> order;
  for (int64_t first = 0; first < query_count; first += kBlock) {
    const int64_t rows = std::min(kBlock, query_count - first);
    const Eigen::Map<const Rows> block(queries + first * kTextFeatureDims, rows, kTextFeatureDims);
    const Rows similarity = block * keys.transpose();
    for (int64_t r = 0; r < rows; ++r) {
      const int64_t q = first + r;
      const int32_t excluded = excluded_clips.empty() ? -1 : excluded_clips[size_t(q)];
      order.clear();
      for (int64_t e = 0; e < memory.count; ++e)
        if (excluded < 0 || memory.clips[e] != excluded) order.push_back(e);
      const size_t take = std::min(order.size(), size_t(std::max(k, 0)));
      auto better = [&](int64_t a, int64_t b) {
        const float sa = similarity(r, a), sb = similarity(r, b);
        return sa > sb || (sa == sb && a < b);
      };
      std::partial_sort(order.begin(), order.begin() + long(take), order.end(), better);
      for (size_t i = 0; i < take; ++i) found[size_t(q)].push_back({order[i], similarity(r, order[i])});
    }
  }
  return found;
}

}  // namespace gesturegen
