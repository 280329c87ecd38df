#include "core/runtime/seq2seq_network.h"

#include <vector>

#include "core/data/dataset.h"
#include "core/runtime/baseline_parts.h"
#include "core/runtime/gru.h"
#include "core/skeleton/ted10.h"
#include "core/text/word_token.h"

namespace gesturegen::runtime {

namespace {

using baselines::EmbeddingTable;

class Seq2SeqNetwork : public BaselineNetwork {
 public:
  Seq2SeqNetwork(const ModelWeights& weights, const BaselineConfig& c) : hidden_(c.hidden), layers_(c.layers) {
    words_ = EmbeddingTable::read(weights, "word_embedding", kWordTokenCount, c.word_embedding_dims);
    encoder_ = Gru::read(weights, "encoder", c.word_embedding_dims, c.hidden, c.layers, true);
    pose_input_ = Linear::read(weights, "pose_input", ted10::kPoseDims + 1, c.hidden);
    attention_query_ = Linear::read(weights, "attention_query", c.hidden, c.hidden);
    attention_keys_ = Linear::read(weights, "attention_keys", c.hidden, c.hidden, false);
    // One score per key: its weight row as a vector.
    attention_score_ = Linear::read(weights, "attention_score", c.hidden, 1, false).weight.row(0);
    decoder_ = Gru::read(weights, "decoder", 2 * c.hidden, c.hidden, c.layers, false);
    output_ = Linear::read(weights, "output", c.hidden, ted10::kPoseDims);
  }

  Sequences poses(const SegmentBatch& in) const override {
    baselines::check_word_tokens(in);
    baselines::check_seed(in);
    const int64_t batch = in.batch;
    std::vector<Matrix> encoder_state;
    const Sequences encoded = baselines::sum_directions(
        encoder_({words_(in.word_tokens), batch, kSegmentFrames}, &encoder_state), hidden_);  // H × (B · 34)
    const Matrix keys = attention_keys_(encoded.values);  // computed once, as the torch module does
    // The decoder starts from each encoder layer's final state, both directions summed.
    std::vector<Matrix> state;
    for (int64_t layer = 0; layer < layers_; ++layer)
      state.push_back(encoder_state[size_t(2 * layer)] + encoder_state[size_t(2 * layer + 1)]);

    const int64_t seed_frames = in.seed.values.size() == 0 ? 0 : in.seed.frames;
    const Eigen::RowVectorXf mask = in.seed_mask.transpose();
    Sequences poses{Matrix(ted10::kPoseDims, batch * kSegmentFrames), batch, kSegmentFrames};
    Matrix previous = Matrix::Zero(ted10::kPoseDims, batch);
    Matrix pose_and_flag(ted10::kPoseDims + 1, batch);
    Sequences step{Matrix(2 * hidden_, batch), batch, 1};
    for (int64_t t = 0; t < kSegmentFrames; ++t) {
      if (t < seed_frames) {  // teacher-forced by the seed where one is given
        const Matrix seed = baselines::frame_of(in.seed, t);
        pose_and_flag.topRows(ted10::kPoseDims) =
            (seed.array().rowwise() * mask.array() + previous.array().rowwise() * (1.f - mask.array())).matrix();
        pose_and_flag.bottomRows(1) = mask;
      } else {
        pose_and_flag.topRows(ted10::kPoseDims) = previous;
        pose_and_flag.bottomRows(1).setZero();
      }
      step.values.topRows(hidden_) = pose_input_(pose_and_flag).cwiseMax(0.f);
      step.values.bottomRows(hidden_) = attention_context(encoded, keys, state.back());
      const Sequences out = decoder_(step, &state);
      previous = output_(out.values);
      for (int64_t b = 0; b < batch; ++b) poses.values.col(b * kSegmentFrames + t) = previous.col(b);
    }
    return poses;
  }

 private:
  // Additive attention of the decoder's top state over the encoder outputs: per sample, the
  // softmax over the 34 frames of score · tanh(key_t + query), and the outputs so weighted.
  Matrix attention_context(const Sequences& encoded, const Matrix& keys, const Matrix& top_state) const {
    const Matrix query = attention_query_(top_state);  // H × B
    Matrix context(hidden_, encoded.batch);
    for (int64_t b = 0; b < encoded.batch; ++b) {
      const Matrix energy = (keys.middleCols(b * kSegmentFrames, kSegmentFrames).colwise() + query.col(b)).array().tanh().matrix();
      Eigen::RowVectorXf scores = attention_score_ * energy;
      scores = (scores.array() - scores.maxCoeff()).exp().matrix();
      scores /= scores.sum();
      context.col(b) = encoded.sample(b) * scores.transpose();
    }
    return context;
  }

  int64_t hidden_, layers_;
  EmbeddingTable words_;
  Gru encoder_, decoder_;
  Linear pose_input_, attention_query_, attention_keys_, output_;
  Eigen::RowVectorXf attention_score_;
};

}  // namespace

std::unique_ptr<BaselineNetwork> read_seq2seq_network(const ModelWeights& weights, const BaselineConfig& config) {
  return std::make_unique<Seq2SeqNetwork>(weights, config);
}

}  // namespace gesturegen::runtime
