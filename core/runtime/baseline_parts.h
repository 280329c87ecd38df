#pragma once
// What the runtime's baselines share (core/model/baseline.h's helpers without libtorch): the
// embedding tables, the seed as a per-frame track, the sum of a bidirectional GRU's directions
// and the checks of the batch fields they read.
#include <cstdint>
#include <string>
#include <vector>

#include "core/runtime/segment_batch.h"
#include "core/runtime/sequence_layers.h"

namespace gesturegen::runtime::baselines {

// torch::nn::Embedding: row i of the stored count × dims weight is entry i.
struct EmbeddingTable {
  Matrix entries;  // dims × count: entry i in column i
  static EmbeddingTable read(const ModelWeights& weights, const std::string& name, int64_t count, int64_t dims);
  int64_t count() const { return entries.cols(); }
  // One column per index (each in 0 … count − 1, which the caller has checked).
  Matrix operator()(const std::vector<int64_t>& indices) const;
};

// baseline.h's seed_track: 28 × (batch · 34) = [seed pose (27); seed flag (1)] per frame. Frame
// t < seed frames of a sample holds seed_mask · seed[t] and the flag seed_mask; every later frame
// holds zeros (the mean pose) and flag 0.
Sequences seed_track(const SegmentBatch& batch);

// A bidirectional GRU's output (2 hidden rows: forward, backward) → the two summed (hidden rows).
Sequences sum_directions(const Sequences& output, int64_t hidden);

// Each sample's column repeated over `frames` frames: width × batch → width × (batch · frames).
Sequences repeat_over_frames(const Matrix& per_sample, int64_t frames);

// Frame t of every sample (width × batch): what a step of an autoregressive decoder reads.
Matrix frame_of(const Sequences& x, int64_t t);

// std::invalid_argument, naming the field, unless the batch's seed and seed_mask fit its size
// (seed frames at most 34; an empty seed is none).
void check_seed(const SegmentBatch& batch);
// std::invalid_argument unless word_tokens holds batch · 34 tokens in 0 … kWordTokenCount − 1.
void check_word_tokens(const SegmentBatch& batch);

}  // namespace gesturegen::runtime::baselines
