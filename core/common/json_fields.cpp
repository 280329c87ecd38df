#include "core/common/json_fields.h"

#include <cmath>

#include "core/common/input_error.h"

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

}  // namespace

JsonFields::JsonFields(const nlohmann::json& object, std::string source, std::string path)
    : object_(object), source_(std::move(source)), path_(std::move(path)) {
  if (!object_.is_object())
    throw InputError(source_, path_.empty() ? "(document)" : path_,
                     std::string("must be a JSON object, not ") + object_.type_name());
}

const nlohmann::json* JsonFields::find(const std::string& key, bool (nlohmann::json::*is_type)() const noexcept,
                                       const char* wanted) const {
  const auto it = object_.find(key);
  if (it == object_.end()) return nullptr;
  if (!((*it).*is_type)()) throw InputError(source_, field(key), std::string("must be ") + wanted + ", not " + it->type_name());
  return &*it;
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
  if (!value) return fallback;
  const std::string range = "[" + std::to_string(minimum) + ", " + std::to_string(maximum) + "]";
  if (value->is_number_unsigned()) {
    const uint64_t v = value->get<uint64_t>();
    if (v > uint64_t(maximum) || (minimum > 0 && v < uint64_t(minimum)))
      throw InputError(source_, field(key), "must lie in " + range + ", not " + value->dump());
    return int64_t(v);
  }
  if (value->is_number_integer()) {
    const int64_t v = value->get<int64_t>();
    if (v < minimum || v > maximum) throw InputError(source_, field(key), "must lie in " + range + ", not " + value->dump());
    return v;
  }
  const double v = value->get<double>();
  if (std::floor(v) != v) throw InputError(source_, field(key), "must be a whole number, not " + value->dump());
  // Compared as doubles before the cast, so the cast is always defined.
  if (!(v >= double(minimum) && v <= double(maximum) && std::fabs(v) < 9.2e18))
    throw InputError(source_, field(key), "must lie in " + range + ", not " + value->dump());
  return int64_t(v);
}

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
