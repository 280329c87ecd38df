#pragma once
// Typed reads of the optional fields of a JSON object that came from outside (a glTF, a dataset
// manifest, a clip's provenance, a tokenizer config). nlohmann's `value("key", fallback)` throws
// its own type_error when the field is there with another type, and `get<int>()` of 1e300 is
// undefined behaviour; both escaped the readers before (docs/robustness.md, Findings). Here an
// absent field gives the fallback, and a field of the wrong type or out of range is an
// InputError naming the file and the field's path.
//
// Whole numbers: a number is whole when its value is, whatever its spelling: 3, 3.0 and 3e0 are
// all the whole number 3, and 3.5 is not. JSON has one number type, and writers such as Python's
// json print 3.0 for a float that holds 3; what the file says is the value.
//
// Our own formats (configs, clips, bone maps, study files) refuse keys they do not know, so a
// typo never silently falls back to a default: read every field, then call refuse_unknown_keys().
// Formats whose extras are legal (glTF) do not call it.
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace gesturegen {

// Where a format keeps its version, and whether a file may leave format and version out.
struct FormatFields {
  std::string version_key = "version";  // safetensors metadata: "format_version"
  bool may_be_left_out = false;         // model configs, hand-written: absent means this build's
};

class JsonFields;

// The names an enum's values have in files: one table per enum, read through
// JsonFields::choice and written through name(), so the two cannot disagree.
template <typename E>
struct EnumNames {
  std::vector<std::pair<E, std::string>> entries;
  // "?" for a value the table lacks (only a cast makes one).
  std::string name(E value) const {
    for (const auto& [e, name] : entries)
      if (e == value) return name;
    return "?";
  }
  // "unet, ast, mixed": the allowed names, for messages.
  std::string list() const {
    std::string names;
    for (const auto& entry : entries) names += (names.empty() ? "" : ", ") + entry.second;
    return names;
  }
};

// The first check of every gesturegen file, one wording for all of them: "format" must be
// `name` and the version `version` (a whole number, or its decimal text: safetensors metadata
// holds strings only). Throws InputError naming the file and the field:
//   "a.clip.json: format: is missing"
//   "a.clip.json: format: must be \"gesturegen-clip\", found \"other\""  (found 3 for a number)
//   "a.clip.json: version: is missing"
//   "a.clip.json: version: is 2; this gesturegen reads version 1"
void check_format(const JsonFields& fields, const std::string& name, int64_t version, const FormatFields& where = {});

class JsonFields {
 public:
  // `path` is the object's place in the document ("accessors[3]"; empty for the top level).
  // Throws InputError when `object` is not a JSON object.
  JsonFields(const nlohmann::json& object, std::string source, std::string path);

  bool has(const std::string& key) const { return object_.contains(key); }
  // Whether the field is there and a string (for a field that is a number or a name).
  bool holds_text(const std::string& key) const { return has(key) && object_.at(key).is_string(); }
  // InputError "is missing" when the field is not there.
  void require(const std::string& key) const;
  // The field's path for messages: "accessors[3].count".
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& source() const { return source_; }

  std::string text(const std::string& key, std::string fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  // A finite number. A parsed file has no others (nlohmann refuses 1e999), but a document built
  // in memory can hold NaN (Python's write_clip checks what it writes through the readers).
  double number(const std::string& key, double fallback) const;
  // A finite number in [minimum, maximum]; the message prints the range as the numbers are
  // written ("must lie in [0, 0.9], not 1.5").
  double number(const std::string& key, double fallback, double minimum, double maximum) const;
  // A whole number (see the top of this file) in [minimum, maximum].
  int64_t integer(const std::string& key, int64_t fallback, int64_t minimum, int64_t maximum) const;
  // A whole number in [0, 2^64 - 1]: seeds, which are uint64.
  uint64_t unsigned_integer(const std::string& key, uint64_t fallback) const;
  // A list of min_count to max_count whole numbers in [minimum, maximum]; a bad one is named by
  // its place ("unet.channels[1]").
  std::vector<int64_t> integer_list(const std::string& key, std::vector<int64_t> fallback, int64_t minimum,
                                    int64_t maximum, size_t min_count, size_t max_count) const;
  // A list of at most max_count non-empty strings.
  std::vector<std::string> text_list(const std::string& key, std::vector<std::string> fallback, size_t max_count) const;
  // One of the names in `names` ("must be one of unet, ast, mixed" otherwise).
  template <typename E>
  E choice(const std::string& key, E fallback, const EnumNames<E>& names) const {
    const nlohmann::json* value = find(key);
    if (!value) return fallback;
    for (const auto& [e, name] : names.entries)
      if (value->is_string() && value->template get<std::string>() == name) return e;
    refuse_choice(key, *value, names.list());
  }
  // The field itself, which must be an array or an object; an empty one when absent. The
  // reference stays valid as long as the object does.
  const nlohmann::json& array(const std::string& key) const;
  // The same for a field that must be there ("is missing" otherwise).
  std::string required_text(const std::string& key) const;
  double required_number(const std::string& key) const;
  int64_t required_integer(const std::string& key, int64_t minimum, int64_t maximum) const;
  const nlohmann::json& object(const std::string& key) const;
  // Fields of a sub-object (an empty one when absent).
  JsonFields fields(const std::string& key) const { return JsonFields(object(key), source_, field(key)); }
  // InputError "is not a known setting" naming the first key no read above asked for (a key
  // read through check_format counts as asked for). Call it once every field is read.
  void refuse_unknown_keys() const;

 private:
  friend void check_format(const JsonFields& fields, const std::string& name, int64_t version,
                           const FormatFields& where);
  // The field when present with the wanted type, nullptr when absent; InputError otherwise.
  const nlohmann::json* find(const std::string& key, bool (nlohmann::json::*is_type)() const noexcept,
                             const char* wanted) const;
  // The same for a field of any type.
  const nlohmann::json* find(const std::string& key) const;
  [[noreturn]] void refuse_choice(const std::string& key, const nlohmann::json& value, const std::string& allowed) const;
  const nlohmann::json& object_;
  std::string source_, path_;
  // The keys asked for so far, for refuse_unknown_keys; reads are const, so this is mutable.
  mutable std::set<std::string> asked_;
};

}  // namespace gesturegen
