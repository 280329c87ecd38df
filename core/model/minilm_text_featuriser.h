#pragma once
// The "minilm" text featuriser (text_featuriser.h): a segment's words → segment_sentence()
// (core/text/segment_sentence.h) → WordPiece ids → the MiniLM encoder → its unit 384-d sentence
// embedding, the paper's text feature X (§3.2). A segment without words gives zeros, as the
// hashed featuriser does, so silence means the same to every model. Many segments are encoded
// in batches: equal sentences once, the rest sorted by length so little padding is computed.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/model/minilm_encoder.h"
#include "core/text/text_featuriser.h"
#include "core/text/wordpiece_tokenizer.h"

namespace gesturegen {

static_assert(kTextFeatureDims == 384, "MiniLM's sentence embeddings are 384-d");

class MiniLmTextFeaturiser : public TextFeaturiser {
 public:
  // batch_size: sentences per forward pass.
  MiniLmTextFeaturiser(MiniLmEncoder encoder, std::shared_ptr<const WordPieceTokenizer> tokenizer, int64_t batch_size = 64);

  TextFeature featurise(const std::vector<std::string>& words) const override;
  std::vector<TextFeature> featurise_all(const std::vector<std::vector<std::string>>& segments) const override;
  std::vector<TextFeature> words_in_context(const std::vector<std::vector<std::string>>& phrases) const override;
  const char* name() const override { return "minilm"; }

  // Sentences (valid UTF-8) → their unit embeddings, in order; "" gives zeros.
  std::vector<TextFeature> embed(const std::vector<std::string>& sentences) const;

  const WordPieceTokenizer& tokenizer() const { return *tokenizer_; }

 private:
  // Encodes `ids` (one row of [CLS] … [SEP] ids each) batch_size_ rows at a time, sorted by length:
  // encode(rows, batch ids, mask) gets each batch, rows[j] the index into `ids` of its row j.
  void for_each_batch(const std::vector<std::vector<int64_t>>& ids,
                      const std::function<void(const std::vector<size_t>&, const torch::Tensor&, const torch::Tensor&)>&
                          encode) const;

  mutable MiniLmEncoder encoder_;  // forward() is not const in libtorch; it changes nothing
  std::shared_ptr<const WordPieceTokenizer> tokenizer_;
  int64_t batch_size_;
};

}  // namespace gesturegen
