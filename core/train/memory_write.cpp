#include "core/train/memory_write.h"

namespace gesturegen {

std::vector<DictionaryUpdate> write_memory(DictionaryNetworkImpl& dictionary, DataParallelGroup* group,
                                           const torch::Tensor& query, const torch::Tensor& target_value,
                                           const PairWriters& writers) {
  if (!group) return dictionary.update(query, target_value, writers);
  // Two all-gathers, the floats and the ids, each packed side by side.
  const int64_t d = query.size(1), words = writers.words.size(1);
  const torch::Tensor floats = group->gather_rows(torch::cat({query.detach(), target_value}, 1));
  const torch::Tensor ids =
      group->gather_rows(torch::cat({writers.segment.unsqueeze(1), writers.clip.unsqueeze(1), writers.words}, 1));
  const PairWriters global_writers{ids.select(1, 0).contiguous(), ids.select(1, 1).contiguous(),
                                   ids.narrow(1, 2, words).contiguous()};
  return dictionary.update(floats.narrow(1, 0, d), floats.narrow(1, d, floats.size(1) - d), global_writers);
}

}  // namespace gesturegen
