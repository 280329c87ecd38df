#pragma once
// Typed reads of the optional fields of a JSON object that came from outside (a glTF, a dataset
// manifest, a clip's provenance, a tokenizer config). nlohmann's `value("key", fallback)` throws
// its own type_error when the field is there with another type, and `get<int>()` of 1e300 is
// undefined behaviour; both escaped the readers before (docs/robustness.md, Findings). Here an
// absent field gives the fallback, and a field of the wrong type or out of range is an
// InputError naming the file and the field's path.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace gesturegen {

// Where a format keeps its version, and whether a file may leave format and version out.
struct FormatFields {
  std::string version_key = "version";  // safetensors metadata: "format_version"
  bool may_be_left_out = false;         // model configs, hand-written: absent means this build's
};

class JsonFields;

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
  // A whole number in [minimum, maximum]; 3.0 counts as 3.
  int64_t integer(const std::string& key, int64_t fallback, int64_t minimum, int64_t maximum) const;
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

 private:
  friend void check_format(const JsonFields& fields, const std::string& name, int64_t version,
                           const FormatFields& where);
  // The field when present with the wanted type, nullptr when absent; InputError otherwise.
  const nlohmann::json* find(const std::string& key, bool (nlohmann::json::*is_type)() const noexcept,
                             const char* wanted) const;
  const nlohmann::json& object_;
  std::string source_, path_;
};

}  // namespace gesturegen
