#pragma once
// The "minilm" text featuriser's rules (text_featuriser.h), over any encoder of WordPiece ids
// that gives unit 384-d sentence embeddings and per-token states: how a segment's words become a
// sentence (segment_sentence.h), how sentences are batched, and how a word is pooled in its
// phrase's context. The encoder itself is a subclass's: libtorch's
// (core/model/minilm_text_featuriser.h) or the runtime's (core/runtime/minilm_text_featuriser.h),
// so both give the same features for the same weights by construction of everything but the
// network.
//   embed        each distinct non-empty sentence is encoded once; "" gives zeros (silence means
//                the same to every model). Sentences are sorted by id count and encoded
//                batch_size at a time, so a batch pads little; the order never changes a result
//                (padding keys get no attention).
//   in context   a phrase is [CLS], each word's pieces as the tokenizer cuts that word alone, [SEP]
//                (pieces past max_length − 2 dropped); a word's feature is the mean of its
//                pieces' last-layer states, divided by its length (at least 1e-12); a word whose
//                pieces were all dropped gives zeros.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/text/text_featuriser.h"
#include "core/text/wordpiece_tokenizer.h"

namespace gesturegen {

// Sentences of ids padded to the longest: what one pass of the encoder reads.
struct WordPieceBatch {
  int64_t rows = 0, length = 0;
  std::vector<int64_t> ids;      // rows × length, row-major; past a row's own length, the pad id
  std::vector<int64_t> lengths;  // each row's real ids ([CLS] … [SEP]), the first ones of its row
};

class SentenceEncoderFeaturiser : public TextFeaturiser {
 public:
  TextFeature featurise(const std::vector<std::string>& words) const override;
  std::vector<TextFeature> featurise_all(const std::vector<std::vector<std::string>>& segments) const override;
  std::vector<TextFeature> words_in_context(const std::vector<std::vector<std::string>>& phrases) const override;
  const char* name() const override { return "minilm"; }

  // Sentences (valid UTF-8) → their unit embeddings, in order; "" gives zeros.
  std::vector<TextFeature> embed(const std::vector<std::string>& sentences) const;

  const WordPieceTokenizer& tokenizer() const { return *tokenizer_; }

 protected:
  // batch_size: sentences per pass of the encoder (at least 1).
  SentenceEncoderFeaturiser(std::shared_ptr<const WordPieceTokenizer> tokenizer, int64_t batch_size);

  // Each row's unit sentence embedding: rows × kTextFeatureDims, row-major.
  virtual std::vector<float> sentence_embeddings(const WordPieceBatch& batch) const = 0;
  // Every token's last-layer state: rows × length × kTextFeatureDims, row-major (the states of
  // padding are never read).
  virtual std::vector<float> token_states(const WordPieceBatch& batch) const = 0;

 private:
  // `ids` (one [CLS] … [SEP] row each) batch_size_ rows at a time, sorted by length:
  // encode(rows, batch) gets each batch, rows[j] the index into `ids` of its row j.
  void for_each_batch(const std::vector<std::vector<int64_t>>& ids,
                      const std::function<void(const std::vector<size_t>&, const WordPieceBatch&)>& encode) const;

  std::shared_ptr<const WordPieceTokenizer> tokenizer_;
  int64_t batch_size_;
};

}  // namespace gesturegen
