#include "core/text/transcript_json.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_file.h"
#include "core/text/utf8_text.h"

namespace gesturegen {

using nlohmann::json;

namespace {

// Shared by the reader and the writer so that the writer never writes what the reader refuses.
void check_word_times(const TimedWord& word, double previous_start, const std::string& source,
                      const std::string& field) {
  if (!std::isfinite(word.start_s)) throw InputError(source, field + ".start", "is not a finite number");
  if (!std::isfinite(word.end_s)) throw InputError(source, field + ".end", "is not a finite number");
  if (word.start_s < 0) throw InputError(source, field + ".start", "is negative");
  if (word.end_s < word.start_s)
    throw InputError(source, field + ".end",
                     "is " + std::to_string(word.end_s) + " s, before its start " + std::to_string(word.start_s) + " s");
  if (word.start_s < previous_start)
    throw InputError(source, field + ".start",
                     "times run backwards: " + std::to_string(word.start_s) +
                         " s is before the previous word's start " + std::to_string(previous_start) + " s");
}

}  // namespace

Transcript parse_transcript_json(const std::string& text, const std::string& source) {
  const json document = parse_json_text(text, source);
  std::string prefix;
  const json* entries = &document;
  if (document.is_object()) {
    const auto it = document.find("words");
    if (it == document.end())
      throw InputError(source, "words", "is missing (a JSON transcript is a list of words or {\"words\": [...]})");
    entries = &*it;
    prefix = "words";
  }
  if (!entries->is_array())
    throw InputError(source, prefix.empty() ? "" : prefix,
                     "must be a list of {\"word\", \"start\", \"end\"} entries");

  Transcript words;
  double previous_start = 0;
  for (size_t i = 0; i < entries->size(); ++i) {
    const std::string field = prefix + "[" + std::to_string(i) + "]";
    const json& entry = (*entries)[i];
    if (!entry.is_object())
      throw InputError(source, field, "must be an object {\"word\", \"start\", \"end\"}, found " + entry.dump());
    const JsonFields fields(entry, source, field);
    // Extra keys of a word stay open in both forms: word lists come from many tools (WhisperX's
    // words carry a "score", our transcribe()'s a "source"), and a misspelt word, start or end is
    // refused anyway, as a missing required field.
    TimedWord word{std::string(trim_separators(fields.required_text("word"))), fields.required_number("start"),
                   fields.required_number("end")};
    check_word_times(word, previous_start, source, field);
    previous_start = word.start_s;
    if (word.word.empty()) continue;  // silence
    words.push_back(std::move(word));
  }
  return words;
}

std::string transcript_to_json_text(const Transcript& words, const std::string& destination) {
  std::string text = "[";
  double previous_start = 0;
  for (size_t i = 0; i < words.size(); ++i) {
    const TimedWord& word = words[i];
    const std::string field = "[" + std::to_string(i) + "]";
    check_word_times(word, previous_start, destination, field);
    previous_start = word.start_s;
    if (find_invalid_utf8(word.word) != std::string::npos)
      throw InputError(destination, field + ".word", "is not valid UTF-8");
    if (trim_separators(word.word).empty())
      throw InputError(destination, field + ".word", "is empty (silence is the absence of a word)");
    nlohmann::ordered_json entry;
    entry["word"] = word.word;
    entry["start"] = word.start_s;
    entry["end"] = word.end_s;
    text += (i == 0 ? "\n  " : ",\n  ") + entry.dump();
  }
  text += words.empty() ? "]\n" : "\n]\n";
  return text;
}

}  // namespace gesturegen
