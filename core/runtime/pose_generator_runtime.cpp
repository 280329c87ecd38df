#include "core/runtime/pose_generator_runtime.h"

#include <cmath>
#include <stdexcept>

#include "core/data/dataset.h"
#include "core/skeleton/ted10.h"
#include "core/text/text_featuriser.h"

namespace gesturegen::runtime {

PoseGeneratorRuntime::PoseGeneratorRuntime(const ModelWeights& weights, const GeneratorConfig& config, int64_t value_dims,
                                           int64_t retrieved_dims, bool anchored)
    : seed_frames_(config.seed_frames), value_dims_(value_dims), retrieved_dims_(retrieved_dims),
      word_feature_dims_(std::max<int64_t>(config.word_feature_dims, 0)), anchored_(anchored),
      audio_encoder_(read_audio_encoder(weights.scoped("audio_encoder."), config)) {
  seed_encoder_ = Linear::read(weights, "seed_encoder", config.seed_frames * ted10::kPoseDims + 1, config.seed_feature_dims);
  if (word_feature_dims_ > 0) word_encoder_ = Linear::read(weights, "word_encoder", kTextFeatureDims, word_feature_dims_);
  int64_t channels = value_dims + retrieved_dims + config.audio_feature_dims + config.seed_feature_dims + word_feature_dims_;
  // The torch Sequential's indices: a Conv1d at every even index, leaky ReLUs between.
  for (int64_t i = 0; i < config.decoder_layers; ++i) {
    decoder_.push_back(Conv1d::read(weights, "decoder." + std::to_string(2 * i), channels, config.decoder_channels, 3, 1, 1));
    channels = config.decoder_channels;
  }
  decoder_.push_back(
      Conv1d::read(weights, "decoder." + std::to_string(2 * config.decoder_layers), channels, ted10::kPoseDims, 1, 1, 0));
  if (config.output_smoothing > 0) {
    // The Gaussian the torch generator builds from the config (it is no tensor of the file).
    const int64_t radius = int64_t(std::ceil(3.0 * config.output_smoothing));
    smoothing_.resize(2 * radius + 1);
    for (int64_t t = -radius; t <= radius; ++t)
      smoothing_[t + radius] = float(std::exp(-0.5 * std::pow(double(t) / config.output_smoothing, 2)));
    smoothing_ /= smoothing_.sum();
  }
  decoder_reach_ = config.decoder_layers + (smoothing_.size() > 0 ? smoothing_.size() / 2 : 0);
}

Sequences PoseGeneratorRuntime::unseeded_input(const Sequences& audio, const Matrix& values, const Sequences& retrieved,
                                               const Sequences& word_features) const {
  const int64_t batch = audio.batch, frames = audio.frames;
  Sequences x{Matrix::Zero(value_dims_ + retrieved_dims_ + word_feature_dims_ + audio.channels(), batch * frames), batch,
              frames};
  int64_t row = 0;
  if (value_dims_ > 0) {
    for (int64_t b = 0; b < batch; ++b) x.values.block(0, b * frames, value_dims_, frames).colwise() = values.col(b);
    row += value_dims_;
  }
  if (retrieved_dims_ > 0) {
    if (retrieved.values.size() > 0) x.values.middleRows(row, retrieved_dims_) = retrieved.values;
    row += retrieved_dims_;
  }
  if (word_feature_dims_ > 0) {
    // No words (an empty input) is zeros in, so the encoder's bias alone.
    if (word_features.values.size() > 0)
      x.values.middleRows(row, word_feature_dims_) = word_encoder_(word_features.values);
    else
      x.values.middleRows(row, word_feature_dims_).colwise() = word_encoder_.bias;
    row += word_feature_dims_;
  }
  x.values.middleRows(row, audio.channels()) = audio.values;
  return x;
}

Matrix PoseGeneratorRuntime::seed_features(const Sequences& seed, const Vector& mask) const {
  const int64_t batch = seed.batch, floats = seed.frames * seed.channels();
  Matrix in(floats + 1, batch);
  for (int64_t b = 0; b < batch; ++b) {
    // A sample's frames one after another, each frame's 27 floats together: torch's reshape.
    in.col(b).head(floats) = Eigen::Map<const Vector>(seed.values.data() + b * floats, floats) * mask[b];
    in(floats, b) = mask[b];
  }
  Matrix features = seed_encoder_(in);
  leaky_relu(features, 0.2f);
  return features;
}

Sequences PoseGeneratorRuntime::decode_input(const Sequences& unseeded, const Matrix& seed_features) const {
  const int64_t batch = unseeded.batch, frames = unseeded.frames;
  Sequences x{Matrix(unseeded.channels() + seed_features.rows(), batch * frames), batch, frames};
  x.values.topRows(unseeded.channels()) = unseeded.values;
  for (int64_t b = 0; b < batch; ++b)
    x.values.block(unseeded.channels(), b * frames, seed_features.rows(), frames).colwise() = seed_features.col(b);
  for (size_t i = 0; i + 1 < decoder_.size(); ++i) {
    x = decoder_[i](x);
    leaky_relu(x.values, 0.2f);
  }
  Sequences out = decoder_.back()(x);
  // The anchor: the retrieved input's motion channels (the value's come first), frame for frame.
  if (anchored_) out.values += unseeded.values.middleRows(value_dims_, ted10::kPoseDims);
  if (smoothing_.size() > 0) {
    // Each channel through the Gaussian, the end frames repeated past the ends (torch's
    // replicate padding) so the ends are not pulled towards zero.
    const int64_t radius = smoothing_.size() / 2;
    Sequences smoothed{Matrix::Zero(out.channels(), out.values.cols()), batch, frames};
    for (int64_t b = 0; b < batch; ++b)
      for (int64_t t = 0; t < frames; ++t)
        for (int64_t j = -radius; j <= radius; ++j) {
          const int64_t source = std::clamp<int64_t>(t + j, 0, frames - 1);
          smoothed.values.col(b * frames + t) += smoothing_[j + radius] * out.values.col(b * frames + source);
        }
    out = std::move(smoothed);
  }
  return out;
}

}  // namespace gesturegen::runtime
