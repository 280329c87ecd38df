#pragma once
// BERT's WordPiece tokenizer, torch-free: text → token ids of the model's own vocabulary
// (vocab.txt: one piece per line, the line number is the id), as the reference tokenizer that
// sentence-transformers runs produces them for one sentence:
//   1. The special tokens of the tokenizer config ([CLS], [SEP], [PAD], [UNK], [MASK]) written
//      literally in the text are matched first, case-sensitively, and become their own ids.
//   2. Every other stretch of text goes through bert_basic_tokenize (bert_basic_tokenizer.h)
//      with the config's lower-casing, accent stripping and CJK splitting.
//   3. Each word longer than max_input_chars_per_word code points becomes [UNK]. Otherwise it
//      is cut greedily, longest piece first, from the left: the first piece as it is, every
//      later one with the "##" prefix; a word with a position no piece matches becomes one
//      [UNK] as a whole.
//   4. [CLS] pieces… [SEP], the pieces cut to max_length − 2 (truncation keeps the start).
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/text/bert_basic_tokenizer.h"

namespace gesturegen {

struct WordPieceSettings {
  BertNormalisation normalisation;
  int max_length = 256;                 // ids per sentence, [CLS] and [SEP] included
  int max_input_chars_per_word = 100;
  std::string continuing_prefix = "##";
  std::string unk_token = "[UNK]", cls_token = "[CLS]", sep_token = "[SEP]", pad_token = "[PAD]",
              mask_token = "[MASK]";
};

class WordPieceTokenizer {
 public:
  // vocab_txt: the text of vocab.txt. Throws InputError(source, …) for an empty vocabulary, a
  // duplicate piece, or special tokens missing from it.
  WordPieceTokenizer(std::string_view vocab_txt, WordPieceSettings settings, const std::string& source);

  // The settings of a Hugging Face tokenizer_config.json (do_lower_case, strip_accents: null
  // means "as do_lower_case", tokenize_chinese_chars, the special tokens, model_max_length)
  // with max_length = min(max_seq_length, model_max_length). Refuses what this tokenizer does
  // not do (another tokenizer_class, do_basic_tokenize false, a never_split list) with an
  // InputError naming `source` and the field.
  static WordPieceSettings settings_from_config(const nlohmann::json& tokenizer_config, int max_seq_length,
                                                int max_input_chars_per_word, const std::string& source);

  // `text` must be valid UTF-8 (InputError otherwise). At least [CLS] [SEP].
  std::vector<int64_t> encode(std::string_view text) const;

  // Pieces of one word as step 3 cuts it (ids), without special tokens.
  std::vector<int64_t> word_pieces(const std::string& word) const;

  int64_t id_of(const std::string& piece) const;  // −1 when the piece is not in the vocabulary
  const std::string& piece(int64_t id) const { return pieces_.at(size_t(id)); }
  int64_t vocabulary_size() const { return int64_t(pieces_.size()); }
  int64_t pad_id() const { return pad_id_; }
  const WordPieceSettings& settings() const { return settings_; }

 private:
  void append_text(std::string_view text, std::vector<int64_t>& ids) const;

  WordPieceSettings settings_;
  std::vector<std::string> pieces_;
  std::unordered_map<std::string, int64_t> ids_;
  int64_t unk_id_ = 0, cls_id_ = 0, sep_id_ = 0, pad_id_ = 0;
  std::vector<std::pair<std::string, int64_t>> specials_;  // matched literally in the text
};

}  // namespace gesturegen
