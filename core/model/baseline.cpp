#include "core/model/baseline.h"

#include "core/data/dataset.h"
#include "core/model/joint_embedding_baseline.h"
#include "core/model/seq2seq_baseline.h"
#include "core/model/trimodal_baseline.h"
#include "core/skeleton/ted10.h"

namespace gesturegen {

std::shared_ptr<BaselineImpl> make_baseline(const ModelConfig& config) {
  switch (config.family) {
    case ModelFamily::Seq2Seq: return std::make_shared<Seq2SeqBaselineImpl>(config);
    case ModelFamily::JointEmbedding: return std::make_shared<JointEmbeddingBaselineImpl>(config);
    case ModelFamily::Trimodal: return std::make_shared<TrimodalBaselineImpl>(config);
    case ModelFamily::MemoryGan: break;
  }
  throw std::invalid_argument("make_baseline: the memory-gan family is not a baseline");
}

torch::Tensor seed_track(const SegmentInputs& inputs) {
  const int64_t batch = inputs.seed.size(0), seed_frames = inputs.seed.size(1);
  auto mask = inputs.seed_mask.reshape({batch, 1, 1}).to(inputs.seed.dtype());
  auto track = torch::zeros({batch, kSegmentFrames, ted10::kPoseDims + 1}, inputs.seed.options());
  track.narrow(1, 0, seed_frames).narrow(2, 0, ted10::kPoseDims).copy_(inputs.seed * mask);
  track.narrow(1, 0, seed_frames).narrow(2, ted10::kPoseDims, 1).copy_(mask.expand({batch, seed_frames, 1}));
  return track;
}

torch::Tensor sum_directions(const torch::Tensor& output, int64_t hidden) {
  return output.narrow(2, 0, hidden) + output.narrow(2, hidden, hidden);
}

torch::nn::GRUOptions gru_options(int64_t input, int64_t hidden, int64_t layers, double dropout, bool bidirectional) {
  return torch::nn::GRUOptions(input, hidden).num_layers(layers).dropout(layers > 1 ? dropout : 0.0)
      .bidirectional(bidirectional).batch_first(true);
}

}  // namespace gesturegen
