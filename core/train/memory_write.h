#pragma once
// The last step of a memory-GAN training step (trainer.h, step 5): the dictionary is updated with
// the batch's (query, target value) pairs and who wrote them, after the generator has read it.
// In data-parallel training every rank applies the whole global batch's pairs in the global
// order, so the ranks keep one dictionary.
#include <vector>

#include <torch/torch.h>

#include "core/model/dictionary_network.h"
#include "core/train/data_parallel.h"

namespace gesturegen {

// query: B × d, this rank's rows; target_value: B × value dims; writers: the
// rows' segment, clip and word tokens. group: nullptr in one process. Returns the updates.
std::vector<DictionaryUpdate> write_memory(DictionaryNetworkImpl& dictionary, DataParallelGroup* group,
                                           const torch::Tensor& query, const torch::Tensor& target_value,
                                           const PairWriters& writers);

}  // namespace gesturegen
