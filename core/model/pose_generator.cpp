#include "core/model/pose_generator.h"

#include "core/data/dataset.h"
#include "core/skeleton/ted10.h"

namespace gesturegen {

namespace nn = torch::nn;
namespace F = torch::nn::functional;

PoseGeneratorImpl::PoseGeneratorImpl(const GeneratorConfig& config, int64_t value_dims)
    : seed_frames_(config.seed_frames), value_dims_(value_dims) {
  audio_encoder_ = register_module("audio_encoder", make_audio_encoder(config));
  seed_encoder_ = register_module(
      "seed_encoder", nn::Linear(config.seed_frames * ted10::kPoseDims + 1, config.seed_feature_dims));
  decoder_ = register_module("decoder", nn::Sequential());
  int64_t channels = value_dims + config.audio_feature_dims + config.seed_feature_dims;
  for (int64_t i = 0; i < config.decoder_layers; ++i) {
    decoder_->push_back(nn::Conv1d(nn::Conv1dOptions(channels, config.decoder_channels, 3).padding(1)));
    decoder_->push_back(nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2)));
    channels = config.decoder_channels;
  }
  decoder_->push_back(nn::Conv1d(nn::Conv1dOptions(channels, ted10::kPoseDims, 1)));
}

torch::Tensor PoseGeneratorImpl::forward(const torch::Tensor& log_mel, const torch::Tensor& seed,
                                         const torch::Tensor& seed_mask, const torch::Tensor& dictionary_value) {
  return decode(encode_audio(log_mel), seed, seed_mask, dictionary_value);
}

torch::Tensor PoseGeneratorImpl::encode_audio(const torch::Tensor& log_mel) {
  return audio_encoder_->forward(log_mel);                               // B × 34 × F
}

torch::Tensor PoseGeneratorImpl::decode(const torch::Tensor& audio, const torch::Tensor& seed,
                                        const torch::Tensor& seed_mask, const torch::Tensor& dictionary_value) {
  const int64_t batch = audio.size(0);
  auto mask = seed_mask.reshape({batch, 1}).to(seed.dtype());
  auto seed_in = torch::cat({seed.reshape({batch, -1}) * mask, mask}, 1);
  auto seed_features = F::leaky_relu(seed_encoder_->forward(seed_in), F::LeakyReLUFuncOptions().negative_slope(0.2));
  std::vector<torch::Tensor> parts;
  if (value_dims_ > 0) parts.push_back(dictionary_value.unsqueeze(1).expand({batch, kSegmentFrames, value_dims_}));
  parts.push_back(audio);
  parts.push_back(seed_features.unsqueeze(1).expand({batch, kSegmentFrames, seed_features.size(1)}));
  auto features = torch::cat(parts, 2).transpose(1, 2);                  // B × C × 34
  return decoder_->forward(features).transpose(1, 2);                    // B × 34 × 27
}

}  // namespace gesturegen
