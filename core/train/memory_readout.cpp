#include "core/train/memory_readout.h"

#include <algorithm>
#include <numeric>
#include <random>

#include "core/common/input_error.h"

namespace gesturegen {

const char* memory_readout_name(MemoryReadout readout) {
  switch (readout) {
    case MemoryReadout::Shuffled: return "shuffled";
    case MemoryReadout::Zeroed: return "zeroed";
    default: return "normal";
  }
}

void check_memory_readout(MemoryReadout readout, bool has_dictionary, const std::string& config_name) {
  if (readout != MemoryReadout::Normal && !has_dictionary)
    throw InputError("arguments", "--memory",
                     std::string("is ") + memory_readout_name(readout) + " but the model has no dictionary (" + config_name + ")");
}

std::vector<int64_t> cross_clip_permutation(const std::vector<int32_t>& clips) {
  const int64_t n = int64_t(clips.size());
  std::vector<int64_t> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(12345);
  std::shuffle(order.begin(), order.end(), rng);
  // A row left with its own clip's read swaps with a random row, when both end up reading
  // another clip's; a few tries are plenty unless one clip holds nearly every row.
  for (int64_t i = 0; i < n; ++i) {
    if (clips[size_t(order[size_t(i)])] != clips[size_t(i)]) continue;
    for (int tries = 0; tries < 64; ++tries) {
      const int64_t j = int64_t(rng() % uint64_t(n));
      if (clips[size_t(order[size_t(j)])] != clips[size_t(i)] && clips[size_t(order[size_t(i)])] != clips[size_t(j)]) {
        std::swap(order[size_t(i)], order[size_t(j)]);
        break;
      }
    }
  }
  return order;
}

}  // namespace gesturegen
