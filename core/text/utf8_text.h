#pragma once
// Small, locale-free UTF-8 helpers for transcripts. Everything here is deterministic and the
// same on every platform (no <locale>, no std::tolower), because text features hash the
// result and must not change between machines.
#include <string>
#include <string_view>

namespace gesturegen {

// Byte offset of the first invalid UTF-8 sequence (overlong forms, surrogates and code points
// above U+10FFFF count as invalid), or std::string_view::npos when `text` is valid.
size_t find_invalid_utf8(std::string_view text);

// Decodes the code point starting at text[pos] and moves pos past it. `text` must be valid
// UTF-8 (see find_invalid_utf8).
char32_t next_code_point(std::string_view text, size_t& pos);

void append_utf8(std::string& out, char32_t code_point);

// Word separators of plain text: ASCII whitespace, U+0085, U+00A0, U+1680, U+2000–U+200B,
// U+2028, U+2029, U+202F, U+205F, U+3000 and U+FEFF.
bool is_word_separator(char32_t code_point);

// Punctuation stripped from the edges of plain-text words: ASCII punctuation !"#$%&'()*+,-./:;<=>?@[\]^_`{|}~,
// U+00A1 ¡, U+00AB «, U+00B7 ·, U+00BB », U+00BF ¿, General Punctuation U+2010–U+205E,
// CJK punctuation U+3000–U+303F and full-width ASCII punctuation U+FF01–U+FF0F, U+FF1A–U+FF20,
// U+FF3B–U+FF40, U+FF5B–U+FF65.
bool is_punctuation(char32_t code_point);

// Lower-cases ASCII, Latin-1 (À–Þ except ×), Latin Extended-A (U+0100–U+017F), Greek
// (Α–Ω) and Cyrillic (Ѐ–Я); other code points are kept as they are. No locale is consulted.
std::string lower_case(std::string_view utf8);

// `text` without leading and trailing word separators.
std::string_view trim_separators(std::string_view text);

}  // namespace gesturegen
