#include "core/runtime/baseline_parts.h"

#include <stdexcept>

#include "core/data/dataset.h"
#include "core/skeleton/ted10.h"
#include "core/text/word_token.h"

namespace gesturegen::runtime::baselines {

namespace {

int64_t seed_frames(const SegmentBatch& batch) { return batch.seed.values.size() == 0 ? 0 : batch.seed.frames; }

[[noreturn]] void refuse(const std::string& field, const std::string& problem) {
  throw std::invalid_argument("SegmentBatch." + field + ": " + problem);
}

}  // namespace

EmbeddingTable EmbeddingTable::read(const ModelWeights& weights, const std::string& name, int64_t count, int64_t dims) {
  // Row-major count × dims is column-major dims × count: each entry's dims stay contiguous.
  const auto& values = weights.floats(name + ".weight", {count, dims}).values;
  return {Eigen::Map<const Matrix>(values.data(), dims, count)};
}

Matrix EmbeddingTable::operator()(const std::vector<int64_t>& indices) const {
  Matrix out(entries.rows(), Eigen::Index(indices.size()));
  for (size_t i = 0; i < indices.size(); ++i) out.col(Eigen::Index(i)) = entries.col(indices[i]);
  return out;
}

Sequences seed_track(const SegmentBatch& batch) {
  const int64_t frames = seed_frames(batch);
  Sequences track{Matrix::Zero(ted10::kPoseDims + 1, batch.batch * kSegmentFrames), batch.batch, kSegmentFrames};
  for (int64_t b = 0; b < batch.batch; ++b) {
    const float mask = batch.seed_mask[b];
    for (int64_t t = 0; t < frames; ++t) {
      auto column = track.values.col(b * kSegmentFrames + t);
      column.head(ted10::kPoseDims) = batch.seed.values.col(b * frames + t) * mask;
      column[ted10::kPoseDims] = mask;
    }
  }
  return track;
}

Sequences sum_directions(const Sequences& output, int64_t hidden) {
  return {output.values.topRows(hidden) + output.values.middleRows(hidden, hidden), output.batch, output.frames};
}

Sequences repeat_over_frames(const Matrix& per_sample, int64_t frames) {
  Sequences out{Matrix(per_sample.rows(), per_sample.cols() * frames), per_sample.cols(), frames};
  for (Eigen::Index b = 0; b < per_sample.cols(); ++b) out.sample(b).colwise() = per_sample.col(b);
  return out;
}

Matrix frame_of(const Sequences& x, int64_t t) {
  Matrix out(x.channels(), x.batch);
  for (int64_t b = 0; b < x.batch; ++b) out.col(b) = x.values.col(b * x.frames + t);
  return out;
}

void check_seed(const SegmentBatch& batch) {
  if (batch.seed_mask.size() != batch.batch)
    refuse("seed_mask", "holds " + std::to_string(batch.seed_mask.size()) + " values for a batch of " + std::to_string(batch.batch));
  if (batch.seed.values.size() == 0) return;
  const Sequences& seed = batch.seed;
  if (seed.channels() != ted10::kPoseDims || seed.batch != batch.batch || seed.frames > kSegmentFrames ||
      seed.values.cols() != seed.batch * seed.frames)
    refuse("seed", "is " + std::to_string(seed.channels()) + " × " + std::to_string(seed.values.cols()) + " for " +
                       std::to_string(seed.batch) + " samples of " + std::to_string(seed.frames) +
                       " frames; a batch of " + std::to_string(batch.batch) + " needs 27 rows and at most 34 frames");
}

void check_word_tokens(const SegmentBatch& batch) {
  if (int64_t(batch.word_tokens.size()) != batch.batch * kSegmentFrames)
    refuse("word_tokens", "holds " + std::to_string(batch.word_tokens.size()) + " tokens; a batch of " +
                              std::to_string(batch.batch) + " needs " + std::to_string(batch.batch * kSegmentFrames));
  for (size_t i = 0; i < batch.word_tokens.size(); ++i)
    if (batch.word_tokens[i] < 0 || batch.word_tokens[i] >= kWordTokenCount)
      refuse("word_tokens[" + std::to_string(i) + "]", "is " + std::to_string(batch.word_tokens[i]) + ", outside 0 … " +
                                                           std::to_string(kWordTokenCount - 1));
}

}  // namespace gesturegen::runtime::baselines
