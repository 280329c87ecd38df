#include "core/runtime/trimodal_network.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/data/dataset.h"
#include "core/runtime/baseline_parts.h"
#include "core/runtime/gru.h"
#include "core/skeleton/ted10.h"
#include "core/text/word_token.h"

namespace gesturegen::runtime {

namespace {

using baselines::EmbeddingTable;

constexpr int64_t kWaveformPadding = 1600;  // samples of zeros on each side: 36,267 → 34 frames
constexpr int64_t kWaveformKernel = 15;
constexpr float kAudioSlope = 0.3f, kOutputSlope = 0.2f;

void relu(Matrix& x) { x = x.cwiseMax(0.f); }

// One residual level of the text TCN: two dilated convs (centred padding keeps the 34 frames),
// ReLU after each, a 1×1 conv on the shortcut where the width changes.
struct TemporalBlock {
  Conv1d first, second;
  Conv1d shortcut;
  bool has_shortcut = false;

  static TemporalBlock read(const ModelWeights& weights, const std::string& name, int64_t in, int64_t out, int64_t kernel,
                            int64_t dilation) {
    const int64_t padding = (kernel - 1) / 2 * dilation;
    TemporalBlock block;
    block.first = Conv1d::read(weights, name + ".body.0", in, out, kernel, 1, padding);
    block.second = Conv1d::read(weights, name + ".body.3", out, out, kernel, 1, padding);
    block.first.dilation = block.second.dilation = dilation;
    block.has_shortcut = in != out;
    if (block.has_shortcut) block.shortcut = Conv1d::read(weights, name + ".shortcut", in, out, 1, 1, 0);
    return block;
  }

  Sequences operator()(const Sequences& x) const {
    Sequences y = first(x);
    relu(y.values);
    y = second(y);
    relu(y.values);
    y.values += has_shortcut ? shortcut(x).values : x.values;
    relu(y.values);
    return y;
  }
};

class TrimodalNetwork : public BaselineNetwork {
 public:
  TrimodalNetwork(const ModelWeights& weights, const BaselineConfig& c) : config_(c) {
    // audio_encoder: conv, norm, leaky ReLU three times (Sequential indices 0–8), then a last conv (9).
    const int64_t channels[] = {1, 16, 32, 64, c.embedding_dims}, strides[] = {5, 6, 6, 6};
    for (int i = 0; i < 4; ++i) {
      audio_convs_.push_back(Conv1d::read(weights, "audio_encoder." + std::to_string(3 * i), channels[i], channels[i + 1],
                                          kWaveformKernel, strides[i], i == 0 ? kWaveformPadding : 0));
      if (i < 3) audio_norms_.push_back(BatchNorm::read(weights, "audio_encoder." + std::to_string(3 * i + 1), channels[i + 1]));
    }
    words_ = EmbeddingTable::read(weights, "word_embedding", kWordTokenCount, c.word_embedding_dims);
    for (int64_t level = 0; level < c.text_levels; ++level)
      text_blocks_.push_back(TemporalBlock::read(weights, "text_encoder." + std::to_string(level),
                                                 level == 0 ? c.word_embedding_dims : c.text_channels, c.text_channels,
                                                 c.text_kernel, int64_t(1) << level));
    text_out_ = Linear::read(weights, "text_features", c.text_channels, c.embedding_dims);
    read_speakers(weights);
    decoder_ = Gru::read(weights, "decoder", ted10::kPoseDims + 1 + 2 * c.embedding_dims + c.speaker_embedding_dims, c.hidden,
                         c.layers, true);
    const int64_t half = std::max<int64_t>(1, c.hidden / 2);
    output_hidden_ = Linear::read(weights, "output.0", c.hidden, half);
    output_ = Linear::read(weights, "output.2", half, ted10::kPoseDims);
  }

  Sequences poses(const SegmentBatch& in) const override {
    baselines::check_word_tokens(in);
    baselines::check_seed(in);
    if (int64_t(in.speaker.size()) != in.batch)
      throw std::invalid_argument("SegmentBatch.speaker: holds " + std::to_string(in.speaker.size()) +
                                  " indices for a batch of " + std::to_string(in.batch));
    const Sequences per_frame = stack_channels(
        stack_channels(baselines::seed_track(in), encode_audio(in.audio, in.batch)),
        stack_channels(encode_text(in.word_tokens, in.batch),
                       baselines::repeat_over_frames(speaker_style(in.speaker), kSegmentFrames)));
    Sequences decoded = baselines::sum_directions(decoder_(per_frame), config_.hidden);
    Matrix hidden = output_hidden_(decoded.values);
    leaky_relu(hidden, kOutputSlope);
    return {output_(hidden), decoded.batch, decoded.frames};
  }

 private:
  void read_speakers(const ModelWeights& weights) {
    const BaselineConfig& c = config_;
    speakers_ = EmbeddingTable::read(weights, "speaker_embedding", c.speaker_count, c.speaker_embedding_dims);
    const Linear mu = Linear::read(weights, "speaker_mu", c.speaker_embedding_dims, c.speaker_embedding_dims);
    // The average training speaker: every speaker's μ weighted by the training samples it had,
    // or a plain mean before any training (the buffer is all zeros then).
    const auto& counts = weights.floats("speaker_frequency", {c.speaker_count}).values;
    Vector frequency = Eigen::Map<const Vector>(counts.data(), c.speaker_count);
    if (double(frequency.sum()) <= 0) frequency.setOnes();
    speaker_mus_ = mu(speakers_.entries);
    average_speaker_ = speaker_mus_ * frequency / frequency.sum();
  }

  // samples × batch → embedding_dims × (batch · 34).
  Sequences encode_audio(const Matrix& audio, int64_t batch) const {
    if (audio.cols() != batch)
      throw std::invalid_argument("SegmentBatch.audio: holds " + std::to_string(audio.cols()) + " segments for a batch of " +
                                  std::to_string(batch));
    // Each segment's samples are one contiguous column: as one channel of `samples` frames.
    Sequences x{Eigen::Map<const Matrix>(audio.data(), 1, audio.size()), batch, audio.rows()};
    int64_t frames = x.frames;
    for (const Conv1d& conv : audio_convs_) frames = conv.output_frames(frames);
    if (frames != kSegmentFrames)
      throw std::invalid_argument("SegmentBatch.audio: the trimodal audio encoder reads " +
                                  std::to_string(kSegmentAudioSamples) + "-sample windows; got " +
                                  std::to_string(audio.rows()) + " samples (" + std::to_string(frames) + " frames)");
    for (size_t i = 0; i < audio_convs_.size(); ++i) {
      x = audio_convs_[i](x);
      if (i < audio_norms_.size()) {
        audio_norms_[i].apply(x.values);
        leaky_relu(x.values, kAudioSlope);
      }
    }
    return x;
  }

  // batch · 34 tokens → embedding_dims × (batch · 34).
  Sequences encode_text(const std::vector<int64_t>& tokens, int64_t batch) const {
    Sequences x{words_(tokens), batch, kSegmentFrames};
    for (const TemporalBlock& block : text_blocks_) x = block(x);
    return {text_out_(x.values), batch, kSegmentFrames};
  }

  // z = μ of each sample's speaker (eval mode draws no style), the average one where unknown:
  // speaker_embedding_dims × batch.
  Matrix speaker_style(const std::vector<int64_t>& speakers) const {
    Matrix z(config_.speaker_embedding_dims, Eigen::Index(speakers.size()));
    for (size_t b = 0; b < speakers.size(); ++b) {
      const int64_t s = speakers[b];
      if (s >= 0 && s < speakers_.count())
        z.col(Eigen::Index(b)) = speaker_mus_.col(s);
      else
        z.col(Eigen::Index(b)) = average_speaker_;
    }
    return z;
  }

  BaselineConfig config_;
  std::vector<Conv1d> audio_convs_;
  std::vector<BatchNorm> audio_norms_;
  EmbeddingTable words_;
  std::vector<TemporalBlock> text_blocks_;
  Linear text_out_;
  EmbeddingTable speakers_;
  Matrix speaker_mus_;  // speaker_embedding_dims × speaker_count: each speaker's μ
  Vector average_speaker_;
  Gru decoder_;
  Linear output_hidden_, output_;
};

}  // namespace

std::unique_ptr<BaselineNetwork> read_trimodal_network(const ModelWeights& weights, const BaselineConfig& config) {
  return std::make_unique<TrimodalNetwork>(weights, config);
}

}  // namespace gesturegen::runtime
