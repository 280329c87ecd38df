#include "core/common/json_fields.h"

#include <cmath>

#include "core/common/input_error.h"
#include "core/common/json_known_keys.h"

namespace gesturegen {

namespace {

const nlohmann::json& empty_array() {
  static const nlohmann::json value = nlohmann::json::array();
  return value;
}

const nlohmann::json& empty_object() {
  static const nlohmann::json value = nlohmann::json::object();
  return value;
}

// A range's end as it would be written: "1024", "0.9", "0.001" (not std::to_string's "1024.000000").
std::string number_text(double v) {
  if (std::floor(v) == v && std::fabs(v) < 1e15) return std::to_string(int64_t(v));
  return nlohmann::json(v).dump();
}

// `value` (a number) as a whole number in [minimum, maximum]; `field` names it in messages.
int64_t whole_number(const nlohmann::json& value, const std::string& source, const std::string& field,
                     int64_t minimum, int64_t maximum) {
  const std::string range = "[" + std::to_string(minimum) + ", " + std::to_string(maximum) + "]";
  if (value.is_number_unsigned()) {
    const uint64_t v = value.get<uint64_t>();
    if (v > uint64_t(maximum) || (minimum > 0 && v < uint64_t(minimum)))
      throw InputError(source, field, "must lie in " + range + ", not " + value.dump());
    return int64_t(v);
  }
  if (value.is_number_integer()) {
    const int64_t v = value.get<int64_t>();
    if (v < minimum || v > maximum) throw InputError(source, field, "must lie in " + range + ", not " + value.dump());
    return v;
  }
  const double v = value.get<double>();
  if (std::floor(v) != v) throw InputError(source, field, "must be a whole number, not " + value.dump());
  // Compared as doubles before the cast, so the cast is always defined.
  if (!(v >= double(minimum) && v <= double(maximum) && std::fabs(v) < 9.2e18))
    throw InputError(source, field, "must lie in " + range + ", not " + value.dump());
  return int64_t(v);
}

}  // namespace

JsonFields::JsonFields(const nlohmann::json& object, std::string source, std::string path)
    : object_(object), source_(std::move(source)), path_(std::move(path)) {
  if (!object_.is_object())
    throw InputError(source_, path_.empty() ? "(document)" : path_,
                     std::string("must be a JSON object, not ") + object_.type_name());
}

const nlohmann::json* JsonFields::find(const std::string& key) const {
  asked_.insert(key);
  const auto it = object_.find(key);
  return it == object_.end() ? nullptr : &*it;
}

const nlohmann::json* JsonFields::find(const std::string& key, bool (nlohmann::json::*is_type)() const noexcept,
                                       const char* wanted) const {
  const nlohmann::json* value = find(key);
  if (value && !(value->*is_type)())
    throw InputError(source_, field(key), std::string("must be ") + wanted + ", not " + value->type_name());
  return value;
}

std::string JsonFields::text(const std::string& key, std::string fallback) const {
  const nlohmann::json* value = find(key, &nlohmann::json::is_string, "a string");
  return value ? value->get<std::string>() : std::move(fallback);
}

bool JsonFields::boolean(const std::string& key, bool fallback) const {
  const nlohmann::json* value = find(key, &nlohmann::json::is_boolean, "true or false");
  return value ? value->get<bool>() : fallback;
}

double JsonFields::number(const std::string& key, double fallback) const {
  const nlohmann::json* value = find(key, &nlohmann::json::is_number, "a number");
  if (!value) return fallback;
  const double v = value->get<double>();
  if (!std::isfinite(v)) throw InputError(source_, field(key), "must be a finite number");
  return v;
}

int64_t JsonFields::integer(const std::string& key, int64_t fallback, int64_t minimum, int64_t maximum) const {
  const nlohmann::json* value = find(key, &nlohmann::json::is_number, "a whole number");
  return value ? whole_number(*value, source_, field(key), minimum, maximum) : fallback;
}

uint64_t JsonFields::unsigned_integer(const std::string& key, uint64_t fallback) const {
  const nlohmann::json* value = find(key, &nlohmann::json::is_number, "a whole number");
  if (!value) return fallback;
  if (value->is_number_unsigned()) return value->get<uint64_t>();
  const std::string range = "[0, " + std::to_string(UINT64_MAX) + "]";
  if (value->is_number_integer()) throw InputError(source_, field(key), "must lie in " + range + ", not " + value->dump());
  const double v = value->get<double>();
  if (std::floor(v) != v) throw InputError(source_, field(key), "must be a whole number, not " + value->dump());
  // 2^64 itself is out of range; compared as a double before the cast, so the cast is defined.
  if (!(v >= 0.0 && v < 18446744073709551616.0))
    throw InputError(source_, field(key), "must lie in " + range + ", not " + value->dump());
  return uint64_t(v);
}

double JsonFields::number(const std::string& key, double fallback, double minimum, double maximum) const {
  const double v = number(key, fallback);
  if (has(key) && !(v >= minimum && v <= maximum))
    throw InputError(source_, field(key), "must lie in [" + number_text(minimum) + ", " + number_text(maximum) +
                                              "], not " + object_.at(key).dump());
  return v;
}

std::vector<int64_t> JsonFields::integer_list(const std::string& key, std::vector<int64_t> fallback, int64_t minimum,
                                              int64_t maximum, size_t min_count, size_t max_count) const {
  const nlohmann::json* value = find(key);
  if (!value) return fallback;
  if (!value->is_array() || value->size() < min_count || value->size() > max_count)
    throw InputError(source_, field(key), "must be a list of " + std::to_string(min_count) + " to " +
                                              std::to_string(max_count) + " whole numbers, not " + value->dump());
  std::vector<int64_t> numbers;
  for (size_t i = 0; i < value->size(); ++i) {
    const nlohmann::json& element = (*value)[i];
    const std::string place = field(key) + "[" + std::to_string(i) + "]";
    if (!element.is_number()) throw InputError(source_, place, std::string("must be a whole number, not ") + element.type_name());
    numbers.push_back(whole_number(element, source_, place, minimum, maximum));
  }
  return numbers;
}

std::vector<std::string> JsonFields::text_list(const std::string& key, std::vector<std::string> fallback,
                                               size_t max_count) const {
  const nlohmann::json* value = find(key);
  if (!value) return fallback;
  if (!value->is_array() || value->size() > max_count)
    throw InputError(source_, field(key), "must be a list of at most " + std::to_string(max_count) + " strings");
  std::vector<std::string> texts;
  for (size_t i = 0; i < value->size(); ++i) {
    const nlohmann::json& element = (*value)[i];
    if (!element.is_string() || element.get<std::string>().empty())
      throw InputError(source_, field(key), "must hold non-empty strings only; [" + std::to_string(i) + "] is " + element.dump());
    texts.push_back(element.get<std::string>());
  }
  return texts;
}

void JsonFields::refuse_choice(const std::string& key, const nlohmann::json& value, const std::string& allowed) const {
  throw InputError(source_, field(key), "must be one of " + allowed + ", not " + value.dump());
}

void refuse_unknown_keys(const nlohmann::json& object, const std::set<std::string>& known, const std::string& source,
                         const std::string& path) {
  if (!object.is_object()) return;
  for (const auto& [key, value] : object.items())
    if (!known.count(key)) throw InputError(source, path.empty() ? key : path + "." + key, "is not a known setting");
}

void JsonFields::refuse_unknown_keys() const { gesturegen::refuse_unknown_keys(object_, asked_, source_, path_); }

std::string JsonFields::required_text(const std::string& key) const {
  require(key);
  return text(key, "");
}

double JsonFields::required_number(const std::string& key) const {
  require(key);
  return number(key, 0.0);
}

int64_t JsonFields::required_integer(const std::string& key, int64_t minimum, int64_t maximum) const {
  require(key);
  return integer(key, 0, minimum, maximum);
}

void JsonFields::require(const std::string& key) const {
  if (!has(key)) throw InputError(source_, field(key), "is missing");
}

const nlohmann::json& JsonFields::array(const std::string& key) const {
  const nlohmann::json* value = find(key, &nlohmann::json::is_array, "an array");
  return value ? *value : empty_array();
}

const nlohmann::json& JsonFields::object(const std::string& key) const {
  const nlohmann::json* value = find(key, &nlohmann::json::is_object, "an object");
  return value ? *value : empty_object();
}

namespace {

bool is_decimal_text(const std::string& text) {
  return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
}

bool is_version(const nlohmann::json& value, int64_t version) {
  if (value.is_number()) return value.get<double>() == double(version);
  return value.is_string() && value.get<std::string>() == std::to_string(version);
}

}  // namespace

void check_format(const JsonFields& fields, const std::string& name, int64_t version, const FormatFields& where) {
  const nlohmann::json& object = fields.object_;
  fields.asked_.insert("format");
  fields.asked_.insert(where.version_key);
  const auto format = object.find("format");
  if (format == object.end()) {
    if (!where.may_be_left_out) fields.require("format");
  } else if (*format != name) {
    throw InputError(fields.source_, fields.field("format"), "must be \"" + name + "\", found " + format->dump());
  }
  const auto found = object.find(where.version_key);
  if (found == object.end()) {
    if (!where.may_be_left_out) fields.require(where.version_key);
    return;
  }
  if (!is_version(*found, version)) {
    const bool decimal_text = found->is_string() && is_decimal_text(found->get<std::string>());
    throw InputError(fields.source_, fields.field(where.version_key),
                     "is " + (decimal_text ? found->get<std::string>() : found->dump()) +
                         "; this gesturegen reads version " + std::to_string(version));
  }
}

}  // namespace gesturegen
