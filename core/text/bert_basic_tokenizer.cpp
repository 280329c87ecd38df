#include "core/text/bert_basic_tokenizer.h"

#include <cstdlib>
#include <memory>

#include <utf8proc.h>

#include "core/common/input_error.h"
#include "core/text/utf8_text.h"

namespace gesturegen {

namespace {

// Unicode's White_Space property (PropList.txt; unchanged since Unicode 6.3).
bool is_white_space(char32_t c) {
  return (c >= 0x09 && c <= 0x0D) || c == 0x20 || c == 0x85 || c == 0xA0 || c == 0x1680 ||
         (c >= 0x2000 && c <= 0x200A) || c == 0x2028 || c == 0x2029 || c == 0x202F || c == 0x205F || c == 0x3000;
}

bool is_other(char32_t c) {  // general category C*
  switch (utf8proc_category(utf8proc_int32_t(c))) {
    case UTF8PROC_CATEGORY_CC:
    case UTF8PROC_CATEGORY_CF:
    case UTF8PROC_CATEGORY_CS:
    case UTF8PROC_CATEGORY_CO:
    case UTF8PROC_CATEGORY_CN:
      return true;
    default:
      return false;
  }
}

bool is_dropped_in_cleaning(char32_t c) {
  if (c == '\t' || c == '\n' || c == '\r') return false;
  return c == 0 || c == 0xFFFD || is_other(c);
}

bool is_cjk_ideograph(char32_t c) {
  return (c >= 0x4E00 && c <= 0x9FFF) || (c >= 0x3400 && c <= 0x4DBF) || (c >= 0x20000 && c <= 0x2A6DF) ||
         (c >= 0x2A700 && c <= 0x2B73F) || (c >= 0x2B740 && c <= 0x2B81F) || (c >= 0x2B920 && c <= 0x2CEAF) ||
         (c >= 0xF900 && c <= 0xFAFF) || (c >= 0x2F800 && c <= 0x2FA1F);
}

bool is_punctuation_mark(char32_t c) {
  if ((c >= 33 && c <= 47) || (c >= 58 && c <= 64) || (c >= 91 && c <= 96) || (c >= 123 && c <= 126)) return true;
  switch (utf8proc_category(utf8proc_int32_t(c))) {
    case UTF8PROC_CATEGORY_PC:
    case UTF8PROC_CATEGORY_PD:
    case UTF8PROC_CATEGORY_PS:
    case UTF8PROC_CATEGORY_PE:
    case UTF8PROC_CATEGORY_PI:
    case UTF8PROC_CATEGORY_PF:
    case UTF8PROC_CATEGORY_PO:
      return true;
    default:
      return false;
  }
}

// Canonical decomposition with canonical ordering of marks (NFD).
std::string nfd(const std::string& utf8) {
  utf8proc_uint8_t* out = nullptr;
  const utf8proc_ssize_t length =
      utf8proc_map(reinterpret_cast<const utf8proc_uint8_t*>(utf8.data()), utf8proc_ssize_t(utf8.size()), &out,
                   utf8proc_option_t(UTF8PROC_STABLE | UTF8PROC_DECOMPOSE));
  if (length < 0) throw InputError("text", "", std::string("cannot be normalised: ") + utf8proc_errmsg(length));
  std::unique_ptr<utf8proc_uint8_t, decltype(&std::free)> owned(out, &std::free);
  return std::string(reinterpret_cast<const char*>(out), size_t(length));
}

}  // namespace

std::vector<std::string> bert_basic_tokenize(std::string_view utf8, const BertNormalisation& normalisation) {
  if (const size_t bad = find_invalid_utf8(utf8); bad != std::string_view::npos)
    throw InputError("text", "byte " + std::to_string(bad), "is not valid UTF-8");

  // Steps 1 and 2: clean and space out CJK ideographs.
  std::string text;
  text.reserve(utf8.size() + 8);
  for (size_t pos = 0; pos < utf8.size();) {
    const char32_t c = next_code_point(utf8, pos);
    if (is_dropped_in_cleaning(c)) continue;
    if (is_white_space(c)) {
      text += ' ';
    } else if (normalisation.split_cjk && is_cjk_ideograph(c)) {
      text += ' ';
      append_utf8(text, c);
      text += ' ';
    } else {
      append_utf8(text, c);
    }
  }
  // Step 3: NFD, then drop the non-spacing marks.
  if (normalisation.strip_accents) {
    const std::string decomposed = nfd(text);
    text.clear();
    for (size_t pos = 0; pos < decomposed.size();) {
      const char32_t c = next_code_point(decomposed, pos);
      if (utf8proc_category(utf8proc_int32_t(c)) != UTF8PROC_CATEGORY_MN) append_utf8(text, c);
    }
  }
  // Steps 4 and 5: lower-case, split at white space and around punctuation.
  std::vector<std::string> words;
  std::string word;
  auto finish_word = [&] {
    if (!word.empty()) words.push_back(std::move(word));
    word.clear();
  };
  for (size_t pos = 0; pos < text.size();) {
    char32_t c = next_code_point(text, pos);
    if (normalisation.lower_case) c = char32_t(utf8proc_tolower(utf8proc_int32_t(c)));
    if (is_white_space(c)) {
      finish_word();
    } else if (is_punctuation_mark(c)) {
      finish_word();
      append_utf8(word, c);
      finish_word();
    } else {
      append_utf8(word, c);
    }
  }
  finish_word();
  return words;
}

}  // namespace gesturegen
