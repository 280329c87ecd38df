#pragma once
// A SegmentInputs batch for network tests: the given log-Mel and text features, silent audio,
// pad words, unknown speaker, and the given seed (zeros and mask 0 when none).
#include <torch/torch.h>

#include "core/data/dataset.h"
#include "core/model/segment_inputs.h"

namespace gesturegen::test {

inline SegmentInputs segment_inputs(int64_t batch, const torch::Tensor& log_mel, const torch::Tensor& text_feature,
                                    const torch::Tensor& seed = {}) {
  SegmentInputs in;
  in.log_mel = log_mel;
  in.text_feature = text_feature;
  in.word_tokens = torch::zeros({batch, kSegmentFrames}, torch::kInt64);
  in.audio = torch::zeros({batch, int64_t(kSegmentAudioSamples)});
  in.speaker = torch::full({batch}, int64_t(-1), torch::kInt64);
  in.seed = seed.defined() ? seed : torch::zeros({batch, 4, 27});
  in.seed_mask = seed.defined() ? torch::ones({batch}) : torch::zeros({batch});
  return in;
}

}  // namespace gesturegen::test
