#pragma once
// The baselines of the paper's Table 2 (the public TED reference implementations' systems,
// written anew): model families of the one GestureNetwork, picked by config.family.
//   seq2seq          text → gesture: word embedding, bidirectional GRU encoder, attention GRU
//                    decoder (seq2seq_baseline.h)
//   joint-embedding  speech and pose encoders into one shared space, one GRU decoder
//                    (joint_embedding_baseline.h)
//   trimodal         raw waveform + words + speaker → bidirectional GRU (trimodal_baseline.h)
// (Speech2Gesture is the memory-gan family without dictionary: assets/configs/speech2gesture.json.)
//
// Every baseline reads one SegmentInputs batch (segment_inputs.h) and answers B × 34 × 27
// mean-subtracted dir-vecs in the dataset frame, like the memory-network generator, so
// training, checkpoints, long-form generation and evaluation treat all families alike.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "core/model/model_config.h"
#include "core/model/segment_inputs.h"

namespace gesturegen {

// One named term of a training loss; the loss is Σ weight · value. The trainer logs each value.
struct LossTerm {
  std::string name;
  torch::Tensor value;   // scalar
  double weight;
};

struct BaselineTrainingStep {
  torch::Tensor poses;            // B × 34 × 27 prediction, with its graph (the discriminator sees it)
  std::vector<LossTerm> losses;   // the baseline's own terms (the trainer adds the adversarial one)
};

class BaselineImpl : public torch::nn::Module {
 public:
  // Generation (and validation): deterministic in eval mode.
  virtual torch::Tensor forward(const SegmentInputs& inputs) = 0;
  // One training forward pass against the target poses (B × 34 × 27, mean-subtracted).
  virtual BaselineTrainingStep training_step(const SegmentInputs& inputs, const torch::Tensor& target) = 0;
  // True where the reference trains against a discriminator (Trimodal, after its warm-up).
  virtual bool uses_discriminator() const { return false; }
  // Parameters per part, e.g. {"word_embedding": n, "encoder": n, "decoder": n}.
  virtual nlohmann::json part_counts() = 0;
};

// The module of config.family (which must not be memory-gan).
std::shared_ptr<BaselineImpl> make_baseline(const ModelConfig& config);

// The seed as a per-frame track, for decoders that read the seed frame by frame:
// B × 34 × 28 = [seed pose (27), seed flag (1)] where frame t < l_seed of a sample with
// seed_mask 1 holds seed[t] and flag 1; every other frame holds zeros (the mean pose) and flag 0.
torch::Tensor seed_track(const SegmentInputs& inputs);

// Sums the two directions of a bidirectional GRU's output: B × T × 2H → B × T × H.
torch::Tensor sum_directions(const torch::Tensor& output, int64_t hidden);

// GRU options shared by the baselines (batch first; dropout between layers only).
torch::nn::GRUOptions gru_options(int64_t input, int64_t hidden, int64_t layers, double dropout, bool bidirectional);

}  // namespace gesturegen
