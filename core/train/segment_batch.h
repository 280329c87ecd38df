#pragma once
// Dataset segments as tensors, for training, validation and evaluation (segment_batch.cpp).
#include <string>
#include <vector>

#include <torch/torch.h>

#include "core/data/dataset.h"
#include "core/model/gesture_network.h"
#include "core/model/segment_inputs.h"

namespace gesturegen {

// The segments `indices` of a split, in that order. The inputs' seed is the first
// `seed_frames` ground-truth frames with mask 1, as in training and the paper's evaluation.
struct SegmentBatch {
  torch::Tensor poses;   // B × 34 × 27, mean-subtracted dir-vecs, dataset frame (the target)
  torch::Tensor segment; // B int64: each segment's index in its split
  torch::Tensor clip;    // B int64: each segment's source clip (Dataset::clip_names index)
  std::vector<std::vector<std::string>> words;  // B × 34: each frame's word ("" = pad)
  SegmentInputs inputs;
};
SegmentBatch make_segment_batch(const Dataset& data, Split split, const std::vector<int64_t>& indices,
                                int64_t seed_frames);

// Rows [begin, begin + count) of a batch, every tensor and the words alike: one rank's shard
// of a global batch in data-parallel training.
SegmentBatch rows_of(const SegmentBatch& batch, int64_t begin, int64_t count);
// The batch with every tensor on `device` (training and validation off the CPU).
SegmentBatch on_device(SegmentBatch batch, torch::Device device);

// Calls fn(batch, first_index) for consecutive batches of at most batch_size segments covering
// the whole split in order.
void for_each_batch(const Dataset& data, Split split, int64_t batch_size, int64_t seed_frames,
                    const std::function<void(const SegmentBatch&, int64_t)>& fn);

// Mean |predict(batch) − batch.poses| over a split, in eval mode without gradients; the batches
// are on the network's device.
double mean_abs_error_on(GestureNetwork& network, const Dataset& data, Split split, int64_t batch_size,
                         const std::function<torch::Tensor(const SegmentBatch&)>& predict);

}  // namespace gesturegen
