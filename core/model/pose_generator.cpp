#include "core/model/pose_generator.h"

#include <cmath>

#include "core/data/dataset.h"
#include "core/skeleton/ted10.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

namespace nn = torch::nn;
namespace F = torch::nn::functional;

PoseGeneratorImpl::PoseGeneratorImpl(const GeneratorConfig& config, int64_t value_dims, int64_t retrieved_dims,
                                     bool anchored)
    : seed_frames_(config.seed_frames), value_dims_(value_dims), retrieved_dims_(retrieved_dims), anchored_(anchored) {
  if (config.output_smoothing > 0) {
    const int64_t radius = int64_t(std::ceil(3.0 * config.output_smoothing));
    auto t = torch::arange(-radius, radius + 1, torch::kFloat32);
    auto taps = torch::exp(-0.5 * (t / config.output_smoothing).pow(2));
    smoothing_ = (taps / taps.sum()).view({1, 1, -1}).repeat({ted10::kPoseDims, 1, 1});
  }
  audio_encoder_ = register_module("audio_encoder", make_audio_encoder(config));
  seed_encoder_ = register_module(
      "seed_encoder", nn::Linear(config.seed_frames * ted10::kPoseDims + 1, config.seed_feature_dims));
  decoder_ = register_module("decoder", nn::Sequential());
  if (config.word_feature_dims > 0)
    word_encoder_ = register_module("word_encoder", nn::Linear(kTextFeatureDims, config.word_feature_dims));
  int64_t channels = value_dims + retrieved_dims + config.audio_feature_dims + config.seed_feature_dims +
                     std::max<int64_t>(config.word_feature_dims, 0);
  for (int64_t i = 0; i < config.decoder_layers; ++i) {
    decoder_->push_back(nn::Conv1d(nn::Conv1dOptions(channels, config.decoder_channels, 3).padding(1)));
    decoder_->push_back(nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2)));
    channels = config.decoder_channels;
  }
  decoder_->push_back(nn::Conv1d(nn::Conv1dOptions(channels, ted10::kPoseDims, 1)));
  // Each 3-tap convolution reaches one frame to each side; the 1-tap output layer none.
  decoder_reach_ = config.decoder_layers + (smoothing_.defined() ? smoothing_.size(2) / 2 : 0);
}

torch::Tensor PoseGeneratorImpl::forward(const torch::Tensor& log_mel, const torch::Tensor& seed,
                                         const torch::Tensor& seed_mask, const torch::Tensor& dictionary_value,
                                         const torch::Tensor& retrieved, const torch::Tensor& word_features) {
  return decode(encode_audio(log_mel), seed, seed_mask, dictionary_value, retrieved, word_features);
}

torch::Tensor PoseGeneratorImpl::encode_audio(const torch::Tensor& log_mel) {
  return audio_encoder_->forward(log_mel);                               // B × 34 × F
}

torch::Tensor PoseGeneratorImpl::decode(const torch::Tensor& audio, const torch::Tensor& seed,
                                        const torch::Tensor& seed_mask, const torch::Tensor& dictionary_value,
                                        const torch::Tensor& retrieved, const torch::Tensor& word_features) {
  return decode_input(unseeded_input(audio, dictionary_value, retrieved, word_features), seed_features(seed, seed_mask));
}

torch::Tensor PoseGeneratorImpl::seed_features(const torch::Tensor& seed, const torch::Tensor& seed_mask) {
  const int64_t batch = seed.size(0);
  auto mask = seed_mask.reshape({batch, 1}).to(seed.dtype());
  auto seed_in = torch::cat({seed.reshape({batch, -1}) * mask, mask}, 1);
  return F::leaky_relu(seed_encoder_->forward(seed_in), F::LeakyReLUFuncOptions().negative_slope(0.2));
}

torch::Tensor PoseGeneratorImpl::unseeded_input(const torch::Tensor& audio, const torch::Tensor& dictionary_value,
                                                const torch::Tensor& retrieved, const torch::Tensor& word_features) {
  const int64_t batch = audio.size(0);
  std::vector<torch::Tensor> parts;
  if (value_dims_ > 0) parts.push_back(dictionary_value.unsqueeze(1).expand({batch, kSegmentFrames, value_dims_}));
  if (retrieved_dims_ > 0) parts.push_back(retrieved);
  if (word_encoder_) {
    const torch::Tensor words = word_features.defined()
                                    ? word_features.to(audio.dtype())
                                    : torch::zeros({batch, kSegmentFrames, kTextFeatureDims}, audio.options());
    parts.push_back(word_encoder_->forward(words));                     // B × 34 × W
  }
  parts.push_back(audio);
  return torch::cat(parts, 2).transpose(1, 2);                           // B × C' × 34
}

torch::Tensor PoseGeneratorImpl::decode_input(const torch::Tensor& unseeded, const torch::Tensor& seed_features) {
  // P is the decoder's last input channels, the same in every frame.
  const auto seed = seed_features.unsqueeze(2).expand({unseeded.size(0), seed_features.size(1), unseeded.size(2)});
  auto out = decoder_->forward(torch::cat({unseeded, seed}, 1));          // B × 27 × T
  // The anchor: the retrieved input's motion channels (V's come first), time for time.
  if (anchored_) out = out + unseeded.narrow(1, value_dims_, ted10::kPoseDims);
  if (smoothing_.defined()) {
    // Replicate the end frames so the filter does not pull the segment's ends towards zero.
    const int64_t radius = smoothing_.size(2) / 2;
    out = F::conv1d(F::pad(out, F::PadFuncOptions({radius, radius}).mode(torch::kReplicate)), smoothing_.to(out.dtype()),
                    F::Conv1dFuncOptions().groups(ted10::kPoseDims));
  }
  return out.transpose(1, 2);                                            // B × T × 27
}

}  // namespace gesturegen
