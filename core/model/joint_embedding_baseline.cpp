#include "core/model/joint_embedding_baseline.h"

#include "core/data/dataset.h"
#include "core/model/audio_encoder.h"
#include "core/model/batch_dropout_layers.h"
#include "core/skeleton/ted10.h"

namespace gesturegen {

namespace nn = torch::nn;

namespace {
// Frames after `layers` stride-2 ConvNorms (kernel 3, padding 1) over `frames`.
int64_t halved(int64_t frames, int layers) {
  for (int i = 0; i < layers; ++i) frames = (frames - 1) / 2 + 1;
  return frames;
}
}  // namespace

JointEmbeddingBaselineImpl::JointEmbeddingBaselineImpl(const ModelConfig& config) : config_(config.baseline) {
  const auto& c = config_;
  speech_conv_ = register_module("speech_encoder", nn::Sequential(ConvNorm(kMels, c.hidden), ConvNorm(c.hidden, c.hidden, 2),
                                                                  ConvNorm(c.hidden, c.hidden, 2), ConvNorm(c.hidden, c.hidden, 2)));
  speech_out_ = register_module("speech_embedding", nn::Linear(c.hidden * halved(kSegmentMelFrames, 3), c.embedding_dims));
  pose_conv_ = register_module("pose_encoder", nn::Sequential(ConvNorm(ted10::kPoseDims, c.hidden), ConvNorm(c.hidden, c.hidden, 2),
                                                              ConvNorm(c.hidden, c.hidden, 2)));
  pose_out_ = register_module("pose_embedding", nn::Linear(c.hidden * halved(kSegmentFrames, 2), c.embedding_dims));
  decoder_ = register_module(
      "decoder", nn::GRU(gru_options(c.embedding_dims + ted10::kPoseDims + 1, c.hidden, c.layers, c.dropout, true)));
  output_ = register_module("output", nn::Linear(c.hidden, ted10::kPoseDims));
}

torch::Tensor JointEmbeddingBaselineImpl::encode_speech(const torch::Tensor& log_mel) {
  return speech_out_->forward(speech_conv_->forward(scale_log_mel(log_mel)).flatten(1));
}

torch::Tensor JointEmbeddingBaselineImpl::encode_poses(const torch::Tensor& poses) {
  return pose_out_->forward(pose_conv_->forward(poses.transpose(1, 2)).flatten(1));
}

torch::Tensor JointEmbeddingBaselineImpl::decode(const torch::Tensor& embedding, const SegmentInputs& inputs) {
  const int64_t batch = embedding.size(0);
  auto per_frame = embedding.unsqueeze(1).expand({batch, kSegmentFrames, embedding.size(1)});
  auto [out, state] = gru_with_batch_dropout(decoder_, torch::cat({per_frame, seed_track(inputs)}, 2));
  return output_->forward(sum_directions(out, config_.hidden));
}

torch::Tensor JointEmbeddingBaselineImpl::forward(const SegmentInputs& inputs) {
  return decode(encode_speech(inputs.log_mel), inputs);
}

BaselineTrainingStep JointEmbeddingBaselineImpl::training_step(const SegmentInputs& inputs, const torch::Tensor& target) {
  auto speech = encode_speech(inputs.log_mel), pose = encode_poses(target);
  BaselineTrainingStep step;
  step.poses = decode(speech, inputs);
  auto pose_reconstruction = decode(pose, inputs);
  step.losses = {{"l1_speech", torch::l1_loss(step.poses, target), config_.regression_weight},
                 {"l1_pose", torch::l1_loss(pose_reconstruction, target), config_.regression_weight},
                 {"embedding_distance", (speech - pose).pow(2).mean(), config_.embedding_weight}};
  return step;
}

nlohmann::json JointEmbeddingBaselineImpl::part_counts() {
  return {{"speech_encoder", parameter_count(*speech_conv_) + parameter_count(*speech_out_)},
          {"pose_encoder", parameter_count(*pose_conv_) + parameter_count(*pose_out_)},
          {"decoder", parameter_count(*decoder_) + parameter_count(*output_)}};
}

}  // namespace gesturegen
