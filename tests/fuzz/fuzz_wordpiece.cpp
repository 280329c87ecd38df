// Text as the MiniLM front end tokenizes it (transcript words, typed sentences): BERT's basic
// tokenization (cleaning, CJK, accents, case, punctuation; utf8proc) and WordPiece over a small
// vocabulary. Whatever the text, the ids are [CLS] … [SEP], within max_length and the vocabulary.
#include <memory>

#include "core/text/wordpiece_tokenizer.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

const gesturegen::WordPieceTokenizer& tokenizer() {
  static const std::unique_ptr<gesturegen::WordPieceTokenizer> instance = [] {
    std::string vocab = "[PAD]\n[UNK]\n[CLS]\n[SEP]\n[MASK]\n";
    for (char c = 'a'; c <= 'z'; ++c) vocab += std::string(1, c) + "\n##" + std::string(1, c) + "\n";
    for (const char* piece : {"the", "so", "when", "look", "here", "##ing", "##ed", "cafe", ".", ",", "!", "?", "'",
                              "-", "\xe6\x97\xa5", "\xe6\x9c\xac", "\xe3\x81\x82", "un", "##able"})
      vocab += std::string(piece) + "\n";
    gesturegen::WordPieceSettings settings;
    settings.max_length = 32;
    settings.max_input_chars_per_word = 24;
    return std::make_unique<gesturegen::WordPieceTokenizer>(vocab, settings, "fuzz vocab");
  }();
  return *instance;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const gesturegen::WordPieceTokenizer& words = tokenizer();
  gesturegen::fuzz::read_or_refuse([&] {
    const std::vector<int64_t> ids = words.encode(gesturegen::fuzz::as_text(data, size));
    if (ids.size() < 2 || ids.size() > 32 || ids.front() != words.id_of("[CLS]") || ids.back() != words.id_of("[SEP]"))
      __builtin_trap();
    for (int64_t id : ids)
      if (id < 0 || id >= words.vocabulary_size()) __builtin_trap();
  });
  return 0;
}
