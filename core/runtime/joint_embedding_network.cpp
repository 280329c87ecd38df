#include "core/runtime/joint_embedding_network.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "core/data/dataset.h"
#include "core/runtime/audio_encoders.h"
#include "core/runtime/baseline_parts.h"
#include "core/runtime/gru.h"
#include "core/skeleton/ted10.h"

namespace gesturegen::runtime {

namespace {

constexpr int kSpeechLayers = 4;

class JointEmbeddingNetwork : public BaselineNetwork {
 public:
  JointEmbeddingNetwork(const ModelWeights& weights, const BaselineConfig& c) : hidden_(c.hidden) {
    int64_t frames = kSegmentMelFrames;
    for (int i = 0; i < kSpeechLayers; ++i) {
      // The first layer keeps the 70 frames; each later one halves them (70 → 35 → 18 → 9).
      const int64_t stride = i == 0 ? 1 : 2;
      const std::string name = "speech_encoder." + std::to_string(i);
      speech_.push_back(ConvNorm::read(weights, name, i == 0 ? kMels : c.hidden, c.hidden, stride));
      frames = speech_.back().conv.output_frames(frames);
    }
    speech_frames_ = frames;
    // torch flattens each sample's hidden × frames features channel by channel (c · frames + t);
    // the runtime holds them frame by frame (t · hidden + c), so the columns are reordered once.
    const Linear stored = Linear::read(weights, "speech_embedding", c.hidden * frames, c.embedding_dims);
    RowMajorMatrix reordered(stored.out(), stored.in());
    for (int64_t ch = 0; ch < c.hidden; ++ch)
      for (int64_t t = 0; t < frames; ++t) reordered.col(t * c.hidden + ch) = stored.weight.col(ch * frames + t);
    speech_embedding_ = Linear::owning(std::move(reordered), stored.bias);
    decoder_ = Gru::read(weights, "decoder", c.embedding_dims + ted10::kPoseDims + 1, c.hidden, c.layers, true);
    output_ = Linear::read(weights, "output", c.hidden, ted10::kPoseDims);
  }

  Sequences poses(const SegmentBatch& in) const override {
    baselines::check_seed(in);
    const Sequences& mel = in.log_mel;
    if (mel.channels() != kMels || mel.batch != in.batch || mel.frames != kSegmentMelFrames ||
        mel.values.cols() != in.batch * kSegmentMelFrames)
      throw std::invalid_argument("SegmentBatch.log_mel: is " + std::to_string(mel.channels()) + " × " +
                                  std::to_string(mel.values.cols()) + "; a batch of " + std::to_string(in.batch) +
                                  " needs 128 mels × (batch · 70 frames)");
    Sequences x = scaled_log_mel(mel);
    for (const ConvNorm& layer : speech_) x = layer(x);
    // Each sample's hidden × frames block is contiguous: one column of the flattened input.
    const Matrix embedding = speech_embedding_(Eigen::Map<const Matrix>(x.values.data(), hidden_ * speech_frames_, in.batch));
    const Sequences per_frame =
        stack_channels(baselines::repeat_over_frames(embedding, kSegmentFrames), baselines::seed_track(in));
    const Sequences decoded = baselines::sum_directions(decoder_(per_frame), hidden_);
    return {output_(decoded.values), decoded.batch, decoded.frames};
  }

 private:
  int64_t hidden_, speech_frames_ = 0;
  std::vector<ConvNorm> speech_;
  Linear speech_embedding_;
  Gru decoder_;
  Linear output_;
};

}  // namespace

std::unique_ptr<BaselineNetwork> read_joint_embedding_network(const ModelWeights& weights, const BaselineConfig& config) {
  return std::make_unique<JointEmbeddingNetwork>(weights, config);
}

}  // namespace gesturegen::runtime
