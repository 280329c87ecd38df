#pragma once
// Words of a plain-text transcript (no times): the text is split at word separators
// (whitespace, see is_word_separator), punctuation is stripped from both edges of each piece
// (is_punctuation: "Hello," → "Hello", "(well)" → "well", "don't" stays "don't"), and pieces
// left empty ("—", "...") are dropped. Case is kept.
#include <string>
#include <vector>

namespace gesturegen {

// `utf8`: valid UTF-8 (see decode_text_file).
std::vector<std::string> plain_text_words(const std::string& utf8);

}  // namespace gesturegen
