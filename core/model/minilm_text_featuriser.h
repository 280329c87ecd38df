#pragma once
// The "minilm" text featuriser (text_featuriser.h) on the libtorch encoder: a segment's words →
// segment_sentence() (core/text/segment_sentence.h) → WordPiece ids → the MiniLM encoder → its
// unit 384-d sentence embedding, the paper's text feature X (§3.2). The rules (silence gives
// zeros, batching, words in context) are SentenceEncoderFeaturiser's
// (core/text/sentence_encoder_featuriser.h), which the runtime's featuriser
// (core/runtime/minilm_text_featuriser.h) shares; this class only runs the network.
#include <memory>

#include "core/model/minilm_encoder.h"
#include "core/text/sentence_encoder_featuriser.h"

namespace gesturegen {

static_assert(kTextFeatureDims == 384, "MiniLM's sentence embeddings are 384-d");

class MiniLmTextFeaturiser : public SentenceEncoderFeaturiser {
 public:
  // batch_size: sentences per forward pass. The encoder's hidden size must be kTextFeatureDims.
  MiniLmTextFeaturiser(MiniLmEncoder encoder, std::shared_ptr<const WordPieceTokenizer> tokenizer, int64_t batch_size = 64);

 protected:
  std::vector<float> sentence_embeddings(const WordPieceBatch& batch) const override;
  std::vector<float> token_states(const WordPieceBatch& batch) const override;

 private:
  mutable MiniLmEncoder encoder_;  // forward() is not const in libtorch; it changes nothing
};

}  // namespace gesturegen
