#pragma once
// The "minilm" text featuriser on the runtime's encoder (minilm_encoder.h): the rules of
// core/text/sentence_encoder_featuriser.h, which the libtorch featuriser
// (core/model/minilm_text_featuriser.h) shares, so the two give the same features for the same
// weights (within 1e-4: tests/unit/model/test_runtime_minilm.cpp).
#include <memory>

#include "core/runtime/minilm_encoder.h"
#include "core/text/sentence_encoder_featuriser.h"

namespace gesturegen::runtime {

class MiniLmTextFeaturiser : public SentenceEncoderFeaturiser {
 public:
  // batch_size: sentences per pass of the encoder. Its hidden size must be kTextFeatureDims. The
  // encoder packs a pass's real tokens, so a large pass costs no padding, and each pass streams
  // every layer's weights again, the larger cost of a short clip's few dozen tokens. 256
  // sentences of a unit's ~15 tokens hold ~25 MB of activations.
  MiniLmTextFeaturiser(std::shared_ptr<const MiniLmEncoder> encoder, std::shared_ptr<const WordPieceTokenizer> tokenizer,
                       int64_t batch_size = 256);

 protected:
  std::vector<float> sentence_embeddings(const WordPieceBatch& batch) const override;
  std::vector<float> token_states(const WordPieceBatch& batch) const override;

 private:
  std::shared_ptr<const MiniLmEncoder> encoder_;
};

}  // namespace gesturegen::runtime
