#include "core/text/textgrid_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <vector>

#include "core/common/input_error.h"
#include "core/text/utf8_text.h"

namespace gesturegen {

namespace {

// Intervals of a tier meet end to start; rounding in other tools' writers may leave them a
// hair apart, which is not "running backwards".
constexpr double kTimeTolerance_s = 1e-6;

struct Token {
  enum Kind { Number, String, Flag } kind;
  double number = 0;
  std::string text;  // String: the unquoted text; Flag: the text between < and >
  int line = 0;
};

const char* kind_name(Token::Kind kind) {
  switch (kind) {
    case Token::Number: return "a number";
    case Token::String: return "a text string";
    case Token::Flag: return "a <flag>";
  }
  return "?";
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

std::optional<double> parse_number(std::string_view word) {
  if (word == "--undefined--") return NAN;  // how Praat writes an undefined number
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  double value = 0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return value;
}

std::vector<Token> tokenise(const std::string& text, const std::string& source) {
  std::vector<Token> tokens;
  int line = 1;
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line, ++i;
    } else if (is_space(c)) {
      ++i;
    } else if (c == '!') {  // comment to the end of the line
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '"') {
      Token token{Token::String, 0, {}, line};
      ++i;
      for (;;) {
        if (i >= text.size())
          throw InputError(source, "line " + std::to_string(token.line),
                           "a text string starting here is never closed (the file is cut short)");
        if (text[i] == '"') {
          if (i + 1 < text.size() && text[i + 1] == '"') {
            token.text += '"', i += 2;
            continue;
          }
          ++i;
          break;
        }
        if (text[i] == '\n') ++line;
        token.text += text[i++];
      }
      tokens.push_back(std::move(token));
    } else if (c == '<') {
      const size_t close = text.find('>', i);
      if (close == std::string::npos)
        throw InputError(source, "line " + std::to_string(line), "a <flag> is never closed (the file is cut short)");
      tokens.push_back({Token::Flag, 0, text.substr(i + 1, close - i - 1), line});
      i = close + 1;
    } else if (c == '[') {  // an index such as `intervals [12]:`
      while (i < text.size() && text[i] != ']' && text[i] != '\n') ++i;
      if (i < text.size() && text[i] == ']') ++i;
    } else {
      const size_t begin = i;
      while (i < text.size() && !is_space(text[i]) && text[i] != '"' && text[i] != '<' &&
             text[i] != '[' && text[i] != '!')
        ++i;
      const std::string_view word(text.data() + begin, i - begin);
      if (auto number = parse_number(word)) tokens.push_back({Token::Number, *number, {}, line});
      // anything else is a label of the long form (`xmin`, `=`, `intervals:`, `tiers?`): skipped
    }
  }
  return tokens;
}

class TokenReader {
 public:
  TokenReader(std::vector<Token> tokens, std::string source, int last_line)
      : tokens_(std::move(tokens)), source_(std::move(source)), last_line_(last_line) {}

  const Token& next(Token::Kind kind, const std::string& what) {
    if (position_ >= tokens_.size())
      throw InputError(source_, "line " + std::to_string(last_line_),
                       "the file is cut short: it ends where " + what + " should follow");
    const Token& token = tokens_[position_];
    if (token.kind != kind) {
      std::string found = kind_name(token.kind);
      if (token.kind == Token::String) found += " \"" + token.text + "\"";
      if (token.kind == Token::Number) found += " " + std::to_string(token.number);
      throw InputError(source_, "line " + std::to_string(token.line),
                       what + " is missing (found " + found + " where " + kind_name(kind) +
                           " should be; the file is cut short or damaged)");
    }
    ++position_;
    return token;
  }
  double number(const std::string& what) { return next(Token::Number, what).number; }
  const std::string& string(const std::string& what) { return next(Token::String, what).text; }
  int line_of_previous() const { return position_ > 0 ? tokens_[position_ - 1].line : 1; }
  size_t remaining() const { return tokens_.size() - position_; }

  long count(const std::string& what) {
    const Token& token = next(Token::Number, what);
    if (!(token.number >= 0) || token.number != std::floor(token.number) || token.number > 1e9)
      throw InputError(source_, "line " + std::to_string(token.line),
                       what + " must be a whole number ≥ 0, found " + std::to_string(token.number));
    return static_cast<long>(token.number);
  }

 private:
  std::vector<Token> tokens_;
  std::string source_;
  int last_line_;
  size_t position_ = 0;
};

struct Interval {
  double xmin = 0, xmax = 0;
  int line = 0;
  std::string text;
};

struct IntervalTier {
  std::string name;
  std::vector<Interval> intervals;
};

bool is_words_tier_name(const std::string& name) {
  return lower_case(trim_separators(name)) == "words";
}

void check_times(const IntervalTier& tier, const std::string& source) {
  double previous_end = 0;
  for (size_t i = 0; i < tier.intervals.size(); ++i) {
    const Interval& interval = tier.intervals[i];
    const std::string field = "line " + std::to_string(interval.line);
    const std::string which = "tier \"" + tier.name + "\" interval " + std::to_string(i + 1) + ": ";
    if (!std::isfinite(interval.xmin) || !std::isfinite(interval.xmax))
      throw InputError(source, field, which + "xmin or xmax is not a finite number");
    if (interval.xmin < 0) throw InputError(source, field, which + "xmin is negative");
    if (interval.xmax < interval.xmin)
      throw InputError(source, field,
                       which + "xmax " + std::to_string(interval.xmax) + " s is before xmin " +
                           std::to_string(interval.xmin) + " s");
    if (i > 0 && interval.xmin < previous_end - kTimeTolerance_s)
      throw InputError(source, field,
                       which + "times run backwards: starts at " + std::to_string(interval.xmin) +
                           " s, before the previous interval ends (" + std::to_string(previous_end) + " s)");
    previous_end = interval.xmax;
  }
}

}  // namespace

TextGridWords parse_textgrid(const std::string& text, const std::string& source) {
  const int last_line = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  TokenReader reader(tokenise(text, source), source, last_line);

  const std::string& file_type = reader.string("the file type (\"ooTextFile\")");
  if (file_type.rfind("ooTextFile", 0) != 0)
    throw InputError(source, "line 1", "is a Praat file of type \"" + file_type + "\", not a text file");
  const std::string& object_class = reader.string("the object class (\"TextGrid\")");
  if (object_class.rfind("TextGrid", 0) != 0)
    throw InputError(source, "line " + std::to_string(reader.line_of_previous()),
                     "is a Praat " + object_class + ", not a TextGrid");
  reader.number("the TextGrid's xmin");
  reader.number("the TextGrid's xmax");
  const Token& tiers_flag = reader.next(Token::Flag, "tiers? <exists>");
  const long tier_count = tiers_flag.text == "exists" ? reader.count("the number of tiers") : 0;

  std::vector<IntervalTier> interval_tiers;
  for (long t = 1; t <= tier_count; ++t) {
    const std::string tier_label = "tier " + std::to_string(t);
    const std::string tier_class = reader.string(tier_label + "'s class");
    IntervalTier tier;
    tier.name = reader.string(tier_label + "'s name");
    const std::string named = "tier " + std::to_string(t) + " (\"" + tier.name + "\")";
    reader.number(named + " xmin");
    reader.number(named + " xmax");
    const long size = reader.count(named + "'s number of intervals or points");
    if (tier_class == "IntervalTier") {
      // Each interval takes three tokens: a declared size the file cannot hold reserves nothing more.
      tier.intervals.reserve(std::min(static_cast<size_t>(size), reader.remaining() / 3));
      for (long k = 1; k <= size; ++k) {
        const std::string at = named + " interval " + std::to_string(k) + " of " + std::to_string(size);
        Interval interval;
        interval.xmin = reader.number(at + ": xmin");
        interval.line = reader.line_of_previous();
        interval.xmax = reader.number(at + ": xmax");
        interval.text = reader.string(at + ": text");
        tier.intervals.push_back(std::move(interval));
      }
      interval_tiers.push_back(std::move(tier));
    } else if (tier_class == "TextTier") {
      for (long k = 1; k <= size; ++k) {
        const std::string at = named + " point " + std::to_string(k) + " of " + std::to_string(size);
        reader.number(at + ": time");
        reader.string(at + ": mark");
      }
    } else {
      throw InputError(source, "line " + std::to_string(reader.line_of_previous()),
                       tier_label + " has the unknown class \"" + tier_class + "\"");
    }
  }
  if (interval_tiers.empty()) throw InputError(source, "", "has no interval tier (no words)");

  const IntervalTier* chosen = &interval_tiers.front();
  for (const IntervalTier& tier : interval_tiers)
    if (is_words_tier_name(tier.name)) {
      chosen = &tier;
      break;
    }
  check_times(*chosen, source);

  TextGridWords result;
  result.tier_name = chosen->name;
  for (const Interval& interval : chosen->intervals) {
    const std::string_view word = trim_separators(interval.text);
    if (word.empty()) continue;  // silence
    result.words.push_back({std::string(word), interval.xmin, interval.xmax});
  }
  return result;
}

}  // namespace gesturegen
