#pragma once
// Dataset segments as tensors, for training and validation (implemented in trainer.cpp).
#include <vector>

#include <torch/torch.h>

#include "core/data/dataset.h"
#include "core/model/gesture_network.h"

namespace gesturegen {

// The segments `indices` of a split, in that order.
struct SegmentBatch {
  torch::Tensor poses;         // B × 34 × 27, mean-subtracted dir-vecs, dataset frame
  torch::Tensor log_mel;       // B × 128 × 70, dB
  torch::Tensor text_feature;  // B × 384
};
SegmentBatch make_segment_batch(const Dataset& data, Split split, const std::vector<int64_t>& indices);

// Mean L1 of the generator on a split (eval mode, seed = ground truth, memory read only).
double validation_l1(GestureNetwork& network, const Dataset& data, Split split, int64_t batch_size);

}  // namespace gesturegen
