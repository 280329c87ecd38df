#pragma once
// BERT's "basic tokenization": text → words and punctuation marks, before WordPiece
// (wordpiece_tokenizer.h) cuts the words into vocabulary pieces. The steps and their order are
// those of the reference tokenizer that sentence-transformers runs (the Hugging Face "fast"
// BertTokenizer: BertNormalizer, then BertPreTokenizer):
//   1. clean: U+0000, U+FFFD and every code point of a general category C* (controls, format
//      characters such as U+200B or U+FEFF, surrogates, private use, unassigned) are dropped,
//      except tab, line feed and carriage return; every White_Space code point becomes ' '.
//   2. CJK: each CJK unified ideograph (U+4E00–U+9FFF, U+3400–U+4DBF, U+20000–U+2A6DF,
//      U+2A700–U+2CEAF, U+F900–U+FAFF, U+2F800–U+2FA1F) gets a space on either side, so it is a
//      word of its own. Hiragana, katakana and hangul are not in these ranges.
//   3. strip accents: canonical decomposition (NFD), then every non-spacing mark (category Mn)
//      is dropped: "café" → "cafe", "ガ" → "カ". Spacing marks (Mc) stay.
//   4. lower-case: per code point, Unicode's simple lower-case mapping.
//   5. split: at White_Space (dropped) and around every punctuation code point (kept as a word
//      of its own): ASCII !"#$%&'()*+,-./:;<=>?@[\]^_`{|}~ and every code point of a general
//      category P* (Pc Pd Ps Pe Pi Pf Po).
// Unicode data (categories, decompositions, case) comes from utf8proc, Debian's libutf8proc.
#include <string>
#include <string_view>
#include <vector>

namespace gesturegen {

struct BertNormalisation {
  bool lower_case = true;     // step 4
  bool strip_accents = true;  // step 3 (the model's "strip_accents": null means = lower_case)
  bool split_cjk = true;      // step 2 ("tokenize_chinese_chars")
};

// `utf8` must be valid UTF-8 (throws InputError("text", …) otherwise). Returns the words in
// order, each non-empty, valid UTF-8.
std::vector<std::string> bert_basic_tokenize(std::string_view utf8, const BertNormalisation& normalisation);

}  // namespace gesturegen
