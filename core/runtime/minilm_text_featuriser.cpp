#include "core/runtime/minilm_text_featuriser.h"

#include <stdexcept>
#include <string>

namespace gesturegen::runtime {

namespace {

// hidden × columns, column-major, is columns × hidden row-major: the layout the rules read.
std::vector<float> values_of(const Matrix& columns) { return {columns.data(), columns.data() + columns.size()}; }

}  // namespace

MiniLmTextFeaturiser::MiniLmTextFeaturiser(std::shared_ptr<const MiniLmEncoder> encoder,
                                           std::shared_ptr<const WordPieceTokenizer> tokenizer, int64_t batch_size)
    : SentenceEncoderFeaturiser(std::move(tokenizer), batch_size), encoder_(std::move(encoder)) {
  if (!encoder_) throw std::invalid_argument("runtime::MiniLmTextFeaturiser: no encoder");
  if (encoder_->config().hidden != kTextFeatureDims)
    throw std::invalid_argument("runtime::MiniLmTextFeaturiser: the encoder's embeddings are " +
                                std::to_string(encoder_->config().hidden) + "-d, text features " +
                                std::to_string(kTextFeatureDims) + "-d");
}

std::vector<float> MiniLmTextFeaturiser::sentence_embeddings(const WordPieceBatch& batch) const {
  return values_of(encoder_->sentence_embeddings(batch.ids, batch.length, batch.lengths));
}

std::vector<float> MiniLmTextFeaturiser::token_states(const WordPieceBatch& batch) const {
  return values_of(encoder_->token_states(batch.ids, batch.length, batch.lengths));
}

}  // namespace gesturegen::runtime
