#pragma once
// One batch of 34-frame segments through a model's networks, as GestureNetwork::generate runs
// them in eval mode: the dictionary's read of each segment's text feature (and its motion moved
// to the segment's words, with retrieved motion), or the given gesture track, then the generator.
// What `gesturegen bench` times the runtime's generator with, beside libtorch's.
#include "core/runtime/runtime_model.h"
#include "core/runtime/segment_batch.h"

namespace gesturegen::runtime {

// 27 × (batch · 34) mean-subtracted dir-vecs.
Sequences generate_segments(const RuntimeModel& model, const SegmentBatch& batch);

}  // namespace gesturegen::runtime
