#include "core/model/trimodal_baseline.h"

#include "core/data/dataset.h"
#include "core/model/audio_encoder.h"
#include "core/model/batch_draws.h"
#include "core/model/batch_dropout_layers.h"
#include "core/skeleton/ted10.h"
#include "core/text/word_token.h"
#include "core/model/synced_batch_norm.h"

namespace gesturegen {

namespace nn = torch::nn;

namespace {

constexpr int64_t kWaveformPadding = 1600;  // samples of zeros on each side: 36,267 → 34 frames

nn::LeakyReLU leaky(double slope) { return nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(slope)); }

// One residual level of the text TCN: two dilated convs (centred padding keeps the length),
// ReLU and dropout after each, a 1×1 conv on the shortcut where the width changes.
class TemporalBlockImpl : public nn::Module {
 public:
  TemporalBlockImpl(int64_t in, int64_t out, int64_t kernel, int64_t dilation, double dropout) {
    const int64_t padding = (kernel - 1) / 2 * dilation;
    auto conv = [&](int64_t from) {
      return nn::Conv1d(nn::Conv1dOptions(from, out, kernel).dilation(dilation).padding(padding));
    };
    body_ = register_module("body", nn::Sequential(conv(in), nn::ReLU(), BatchDropout(dropout),
                                                   conv(out), nn::ReLU(), BatchDropout(dropout)));
    if (in != out) shortcut_ = register_module("shortcut", nn::Conv1d(nn::Conv1dOptions(in, out, 1)));
  }
  torch::Tensor forward(const torch::Tensor& x) {
    return torch::relu(body_->forward(x) + (shortcut_ ? shortcut_->forward(x) : x));
  }

 private:
  nn::Sequential body_{nullptr};
  nn::Conv1d shortcut_{nullptr};
};
TORCH_MODULE(TemporalBlock);

}  // namespace

TrimodalBaselineImpl::TrimodalBaselineImpl(const ModelConfig& config) : config_(config.baseline) {
  const auto& c = config_;
  auto strided = [](int64_t in, int64_t out, int64_t stride, int64_t padding = 0) {
    return nn::Conv1d(nn::Conv1dOptions(in, out, 15).stride(stride).padding(padding));
  };
  audio_encoder_ = register_module("audio_encoder", nn::Sequential(
      strided(1, 16, 5, kWaveformPadding), SyncedBatchNorm1d(16), leaky(0.3),
      strided(16, 32, 6), SyncedBatchNorm1d(32), leaky(0.3),
      strided(32, 64, 6), SyncedBatchNorm1d(64), leaky(0.3),
      strided(64, c.embedding_dims, 6)));
  words_ = register_module("word_embedding", nn::Embedding(kWordTokenCount, c.word_embedding_dims));
  text_encoder_ = register_module("text_encoder", nn::Sequential());
  for (int64_t level = 0; level < c.text_levels; ++level)
    text_encoder_->push_back(TemporalBlock(level == 0 ? c.word_embedding_dims : c.text_channels, c.text_channels,
                                           c.text_kernel, int64_t(1) << level, c.dropout));
  text_out_ = register_module("text_features", nn::Linear(c.text_channels, c.embedding_dims));
  speakers_ = register_module("speaker_embedding", nn::Embedding(c.speaker_count, c.speaker_embedding_dims));
  speaker_mu_ = register_module("speaker_mu", nn::Linear(c.speaker_embedding_dims, c.speaker_embedding_dims));
  speaker_log_variance_ =
      register_module("speaker_log_variance", nn::Linear(c.speaker_embedding_dims, c.speaker_embedding_dims));
  speaker_frequency_ = register_buffer("speaker_frequency", torch::zeros({c.speaker_count}));
  const int64_t per_frame = ted10::kPoseDims + 1 + 2 * c.embedding_dims + c.speaker_embedding_dims;
  decoder_ = register_module("decoder", nn::GRU(gru_options(per_frame, c.hidden, c.layers, c.dropout, true)));
  const int64_t half = std::max<int64_t>(1, c.hidden / 2);
  output_ = register_module("output", nn::Sequential(nn::Linear(c.hidden, half), leaky(0.2), nn::Linear(half, ted10::kPoseDims)));
}

torch::Tensor TrimodalBaselineImpl::encode_audio(const torch::Tensor& audio) {
  auto features = audio_encoder_->forward(audio.unsqueeze(1));  // B × E × frames
  TORCH_CHECK(features.size(2) == kSegmentFrames, "the trimodal audio encoder reads ", kSegmentAudioSamples,
              "-sample windows; got ", audio.size(1), " samples (", features.size(2), " frames)");
  return features.transpose(1, 2);
}

torch::Tensor TrimodalBaselineImpl::encode_text(const torch::Tensor& word_tokens) {
  auto embedded = words_->forward(word_tokens).transpose(1, 2);  // B × W × 34
  return text_out_->forward(text_encoder_->forward(embedded).transpose(1, 2));
}

TrimodalBaselineImpl::Speaker TrimodalBaselineImpl::encode_speaker(const torch::Tensor& speaker, bool sample) {
  auto known = speaker.ge(0).logical_and(speaker.lt(config_.speaker_count));
  auto embedded = speakers_->forward(torch::where(known, speaker, torch::zeros_like(speaker)));
  Speaker out;
  auto mu = speaker_mu_->forward(embedded), log_variance = speaker_log_variance_->forward(embedded);
  auto z = sample ? mu + torch::exp(0.5 * log_variance) * batch_randn_like(mu) : mu;
  // The average training speaker, for unknown speakers (a plain mean before any training).
  auto all_mu = speaker_mu_->forward(speakers_->weight);                       // count × S
  auto frequency = speaker_frequency_.sum().item<double>() > 0 ? speaker_frequency_ : torch::ones_like(speaker_frequency_);
  auto average = (frequency.unsqueeze(1) * all_mu).sum(0) / frequency.sum();   // S
  out.z = torch::where(known.unsqueeze(1), z, average.unsqueeze(0).expand_as(z));
  auto rows = known.nonzero().squeeze(1);
  out.mu = mu.index_select(0, rows);
  out.log_variance = log_variance.index_select(0, rows);
  return out;
}

torch::Tensor TrimodalBaselineImpl::decode(const SegmentInputs& inputs, const torch::Tensor& speaker_z) {
  const int64_t batch = inputs.audio.size(0);
  auto speaker = speaker_z.unsqueeze(1).expand({batch, kSegmentFrames, speaker_z.size(1)});
  auto per_frame = torch::cat({seed_track(inputs), encode_audio(inputs.audio), encode_text(inputs.word_tokens), speaker}, 2);
  auto [out, state] = gru_with_batch_dropout(decoder_, per_frame);
  return output_->forward(sum_directions(out, config_.hidden));
}

torch::Tensor TrimodalBaselineImpl::forward(const SegmentInputs& inputs) {
  return decode(inputs, encode_speaker(inputs.speaker, is_training()).z);
}

BaselineTrainingStep TrimodalBaselineImpl::training_step(const SegmentInputs& inputs, const torch::Tensor& target) {
  {
    torch::NoGradGuard no_grad;  // count the speakers before drawing the average from them
    auto known = inputs.speaker.ge(0).logical_and(inputs.speaker.lt(config_.speaker_count));
    auto rows = inputs.speaker.masked_select(known);
    speaker_frequency_.index_add_(0, rows, torch::ones({rows.size(0)}, speaker_frequency_.options()));
  }
  const Speaker speaker = encode_speaker(inputs.speaker, true);
  BaselineTrainingStep step;
  step.poses = decode(inputs, speaker.z);
  auto kl = speaker.mu.size(0) == 0
                ? torch::zeros({}, step.poses.options())
                : -0.5 * (1 + speaker.log_variance - speaker.mu.pow(2) - speaker.log_variance.exp()).mean();
  step.losses = {{"huber", torch::smooth_l1_loss(step.poses, target), config_.regression_weight},
                 {"kl", kl, config_.kl_weight}};
  return step;
}

nlohmann::json TrimodalBaselineImpl::part_counts() {
  return {{"audio_encoder", parameter_count(*audio_encoder_)},
          {"word_embedding", parameter_count(*words_)},
          {"text_encoder", parameter_count(*text_encoder_) + parameter_count(*text_out_)},
          {"speaker_embedding", parameter_count(*speakers_) + parameter_count(*speaker_mu_) +
                                    parameter_count(*speaker_log_variance_)},
          {"decoder", parameter_count(*decoder_) + parameter_count(*output_)}};
}

}  // namespace gesturegen
