#include "core/text/wordpiece_tokenizer.h"

#include <algorithm>

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/text/utf8_text.h"

namespace gesturegen {

WordPieceTokenizer::WordPieceTokenizer(std::string_view vocab_txt, WordPieceSettings settings, const std::string& source)
    : settings_(std::move(settings)) {
  // As the reference reads vocab.txt: one piece per line, only the line feed removed.
  for (size_t start = 0; start < vocab_txt.size();) {
    size_t end = vocab_txt.find('\n', start);
    if (end == std::string_view::npos) end = vocab_txt.size();
    std::string piece(vocab_txt.substr(start, end - start));
    if (!ids_.emplace(piece, int64_t(pieces_.size())).second)
      throw InputError(source, "vocab.txt line " + std::to_string(pieces_.size() + 1),
                       "repeats the piece \"" + piece + "\"");
    pieces_.push_back(std::move(piece));
    start = end + 1;
  }
  if (pieces_.empty()) throw InputError(source, "vocab.txt", "is empty");
  if (settings_.max_length < 2) throw InputError(source, "max_length", "must leave room for [CLS] and [SEP]");
  auto special = [&](const std::string& token, const char* role) {
    const int64_t id = id_of(token);
    if (id < 0) throw InputError(source, std::string("tokenizer_config.") + role, "\"" + token + "\" is not in vocab.txt");
    specials_.emplace_back(token, id);
    return id;
  };
  unk_id_ = special(settings_.unk_token, "unk_token");
  cls_id_ = special(settings_.cls_token, "cls_token");
  sep_id_ = special(settings_.sep_token, "sep_token");
  pad_id_ = special(settings_.pad_token, "pad_token");
  special(settings_.mask_token, "mask_token");
}

WordPieceSettings WordPieceTokenizer::settings_from_config(const nlohmann::json& config, int max_seq_length,
                                                           int max_input_chars_per_word, const std::string& source) {
  if (!config.is_object()) throw InputError(source, "tokenizer_config", "must be a JSON object");
  auto field = [&](const char* key) { return "tokenizer_config." + std::string(key); };
  auto flag = [&](const char* key, bool fallback) {
    if (!config.contains(key) || config.at(key).is_null()) return fallback;
    if (!config.at(key).is_boolean()) throw InputError(source, field(key), "must be true, false or null");
    return config.at(key).get<bool>();
  };
  auto token = [&](const char* key, const std::string& fallback) {
    if (!config.contains(key)) return fallback;
    const auto& value = config.at(key);
    if (value.is_string()) return value.get<std::string>();
    // Newer configs write an AddedToken object {"content": …}.
    if (value.is_object() && value.contains("content") && value.at("content").is_string())
      return value.at("content").get<std::string>();
    throw InputError(source, field(key), "must be a token string");
  };
  const std::string tokenizer_class = JsonFields(config, source, "tokenizer_config").text("tokenizer_class", "BertTokenizer");
  if (tokenizer_class != "BertTokenizer" && tokenizer_class != "BertTokenizerFast")
    throw InputError(source, field("tokenizer_class"), "is \"" + tokenizer_class + "\"; only BERT's WordPiece is implemented");
  if (!flag("do_basic_tokenize", true))
    throw InputError(source, field("do_basic_tokenize"), "is false; only the basic tokenization path is implemented");
  if (config.contains("never_split") && !config.at("never_split").is_null() &&
      !(config.at("never_split").is_array() && config.at("never_split").empty()))
    throw InputError(source, field("never_split"), "lists words; a never_split list is not implemented");

  WordPieceSettings s;
  s.normalisation.lower_case = flag("do_lower_case", true);
  s.normalisation.strip_accents = flag("strip_accents", s.normalisation.lower_case);
  s.normalisation.split_cjk = flag("tokenize_chinese_chars", true);
  s.unk_token = token("unk_token", s.unk_token);
  s.cls_token = token("cls_token", s.cls_token);
  s.sep_token = token("sep_token", s.sep_token);
  s.pad_token = token("pad_token", s.pad_token);
  s.mask_token = token("mask_token", s.mask_token);
  s.max_length = max_seq_length;
  if (config.contains("model_max_length") && config.at("model_max_length").is_number_integer())
    s.max_length = int(std::min<int64_t>(max_seq_length, config.at("model_max_length").get<int64_t>()));
  s.max_input_chars_per_word = max_input_chars_per_word;
  if (s.max_length < 2) throw InputError(source, "max_seq_length", "must be at least 2 ([CLS] and [SEP])");
  if (s.max_input_chars_per_word < 1) throw InputError(source, "max_input_chars_per_word", "must be at least 1");
  return s;
}

int64_t WordPieceTokenizer::id_of(const std::string& piece) const {
  const auto it = ids_.find(piece);
  return it == ids_.end() ? -1 : it->second;
}

std::vector<int64_t> WordPieceTokenizer::word_pieces(const std::string& word) const {
  // Code point boundaries of the word, so pieces never split a character.
  std::vector<size_t> bounds;
  for (size_t pos = 0; pos < word.size();) {
    bounds.push_back(pos);
    next_code_point(word, pos);
  }
  bounds.push_back(word.size());
  const size_t chars = bounds.size() - 1;
  if (chars > size_t(settings_.max_input_chars_per_word)) return {unk_id_};

  std::vector<int64_t> pieces;
  for (size_t start = 0; start < chars;) {
    int64_t found = -1;
    size_t end = chars;
    for (; end > start; --end) {
      std::string candidate = word.substr(bounds[start], bounds[end] - bounds[start]);
      if (start > 0) candidate = settings_.continuing_prefix + candidate;
      if ((found = id_of(candidate)) >= 0) break;
    }
    if (found < 0) return {unk_id_};
    pieces.push_back(found);
    start = end;
  }
  return pieces;
}

void WordPieceTokenizer::append_text(std::string_view text, std::vector<int64_t>& ids) const {
  for (const std::string& word : bert_basic_tokenize(text, settings_.normalisation))
    for (const int64_t id : word_pieces(word)) ids.push_back(id);
}

std::vector<int64_t> WordPieceTokenizer::encode(std::string_view text) const {
  if (const size_t bad = find_invalid_utf8(text); bad != std::string_view::npos)
    throw InputError("text", "byte " + std::to_string(bad), "is not valid UTF-8");
  std::vector<int64_t> ids = {cls_id_};
  // Special tokens written in the text: the leftmost match wins, the longest at one place.
  size_t pos = 0;
  while (pos < text.size()) {
    size_t best = std::string_view::npos, best_length = 0;
    int64_t best_id = -1;
    for (const auto& [token, id] : specials_) {
      const size_t at = text.find(token, pos);
      if (at == std::string_view::npos) continue;
      if (at < best || (at == best && token.size() > best_length)) best = at, best_length = token.size(), best_id = id;
    }
    if (best == std::string_view::npos) break;
    append_text(text.substr(pos, best - pos), ids);
    ids.push_back(best_id);
    pos = best + best_length;
  }
  append_text(text.substr(std::min(pos, text.size())), ids);
  if (ids.size() > size_t(settings_.max_length - 1)) ids.resize(size_t(settings_.max_length - 1));
  ids.push_back(sep_id_);
  return ids;
}

}  // namespace gesturegen
