#include "core/text/plain_text_words.h"

#include "core/text/utf8_text.h"

namespace gesturegen {

namespace {

std::string strip_edge_punctuation(std::string_view piece) {
  size_t begin = 0, end = piece.size();
  while (begin < end) {
    size_t next = begin;
    if (!is_punctuation(next_code_point(piece, next))) break;
    begin = next;
  }
  while (end > begin) {
    size_t start = end - 1;
    while (start > begin && (static_cast<unsigned char>(piece[start]) & 0xC0) == 0x80) --start;
    size_t probe = start;
    if (!is_punctuation(next_code_point(piece, probe))) break;
    end = start;
  }
  return std::string(piece.substr(begin, end - begin));
}

}  // namespace

std::vector<std::string> plain_text_words(const std::string& utf8) {
  std::vector<std::string> words;
  const std::string_view text(utf8);
  size_t pos = 0, piece_begin = 0;
  auto finish_piece = [&](size_t piece_end) {
    if (piece_end > piece_begin) {
      std::string word = strip_edge_punctuation(text.substr(piece_begin, piece_end - piece_begin));
      if (!word.empty()) words.push_back(std::move(word));
    }
  };
  while (pos < text.size()) {
    const size_t here = pos;
    if (is_word_separator(next_code_point(text, pos))) {
      finish_piece(here);
      piece_begin = pos;
    }
  }
  finish_piece(text.size());
  return words;
}

}  // namespace gesturegen
