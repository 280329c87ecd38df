#include "core/model_files/safetensors_layout.h"

#include <algorithm>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/common/json_file.h"

namespace gesturegen {

namespace {

constexpr uint64_t kMaxHeaderBytes = uint64_t{100} << 20;

struct DTypeSize {
  const char* name;
  int bytes;
};
constexpr DTypeSize kDTypes[] = {{"F32", 4}, {"F64", 8}, {"F16", 2}, {"I64", 8},
                                 {"I32", 4}, {"U8", 1},  {"I8", 1},  {"BOOL", 1}};

// A JSON value as a non-negative whole number that fits int64, or false.
bool whole_number(const nlohmann::json& value, uint64_t& out) {
  if (value.is_number_unsigned()) {
    out = value.get<uint64_t>();
  } else if (value.is_number_integer()) {
    const int64_t v = value.get<int64_t>();
    if (v < 0) return false;
    out = static_cast<uint64_t>(v);
  } else {
    return false;
  }
  return out <= static_cast<uint64_t>(INT64_MAX);
}

}  // namespace

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string text = "[";
  for (size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
  return text + "]";
}

int safetensors_element_bytes(const std::string& dtype) {
  for (const auto& d : kDTypes)
    if (dtype == d.name) return d.bytes;
  return 0;
}

SafetensorsLayout parse_safetensors_layout(std::string_view file, const std::string& source) {
  if (file.size() < 8) throw InputError(source, "header length", "file is shorter than 8 bytes: not a safetensors file");
  uint64_t header_size = 0;
  for (int i = 0; i < 8; ++i) header_size |= uint64_t(uint8_t(file[i])) << (8 * i);
  if (header_size > file.size() - 8 || header_size > kMaxHeaderBytes)
    throw InputError(source, "header length", "says " + std::to_string(header_size) + " bytes but the file has " +
                                                  std::to_string(file.size()) + ": truncated or not a safetensors file");
  const std::string_view header_text = file.substr(8, header_size);
  const nlohmann::json header = parse_json_text(header_text, source, "header");
  if (!header.is_object()) throw InputError(source, "header", "must be a JSON object");

  SafetensorsLayout layout;
  layout.data_offset = 8 + header_size;
  const uint64_t data_size = file.size() - layout.data_offset;
  for (const auto& [name, entry] : header.items()) {
    if (name == "__metadata__") {
      if (!entry.is_object()) throw InputError(source, "__metadata__", "must be an object of strings");
      for (const auto& [key, value] : entry.items()) {
        if (!value.is_string()) throw InputError(source, "__metadata__." + key, "must be a string");
        layout.metadata[key] = value.get<std::string>();
      }
      continue;
    }
    const std::string field = "header." + name;
    if (!entry.is_object() || !entry.contains("dtype") || !entry.contains("shape") || !entry.contains("data_offsets"))
      throw InputError(source, field, "needs dtype, shape and data_offsets");
    SafetensorsEntry tensor;
    tensor.name = name;
    const auto& dtype = entry["dtype"];
    tensor.dtype = dtype.is_string() ? dtype.get<std::string>() : std::string();
    tensor.element_bytes = safetensors_element_bytes(tensor.dtype);
    if (tensor.element_bytes == 0) throw InputError(source, field + ".dtype", "is not a supported dtype: " + dtype.dump());

    // The byte size the shape needs, never overflowing: it must equal the declared range, which
    // lies inside the file, so a shape can never claim more memory than the file holds.
    if (!entry["shape"].is_array()) throw InputError(source, field + ".shape", "must be a list");
    uint64_t bytes = static_cast<uint64_t>(tensor.element_bytes);
    bool overflow = false;
    for (const auto& s : entry["shape"]) {
      uint64_t extent = 0;
      if (!whole_number(s, extent)) throw InputError(source, field + ".shape", "must hold non-negative integers");
      tensor.shape.push_back(static_cast<int64_t>(extent));
      if (extent != 0 && bytes > UINT64_MAX / extent) overflow = true;
      else bytes *= extent;
    }
    if (std::find(tensor.shape.begin(), tensor.shape.end(), 0) != tensor.shape.end()) bytes = 0, overflow = false;
    const auto& offsets = entry["data_offsets"];
    if (!offsets.is_array() || offsets.size() != 2 || !whole_number(offsets[0], tensor.begin) ||
        !whole_number(offsets[1], tensor.end))
      throw InputError(source, field + ".data_offsets", "must be [begin, end] byte offsets");
    if (tensor.begin > tensor.end || tensor.end > data_size)
      throw InputError(source, field + ".data_offsets",
                       "runs outside the file's " + std::to_string(data_size) + " data bytes");
    if (overflow || tensor.end - tensor.begin != bytes)
      throw InputError(source, field + ".data_offsets",
                       "cover " + std::to_string(tensor.end - tensor.begin) + " bytes but the shape needs " +
                           (overflow ? std::string("more than 2^64") : std::to_string(bytes)));
    layout.tensors.push_back(std::move(tensor));
  }

  std::vector<std::pair<uint64_t, uint64_t>> ranges;
  for (const SafetensorsEntry& tensor : layout.tensors) ranges.push_back({tensor.begin, tensor.end});
  std::sort(ranges.begin(), ranges.end());
  uint64_t expected = 0;
  for (const auto& [begin, end] : ranges) {
    if (begin != expected)
      throw InputError(source, "header", "tensor data overlaps or leaves a hole at byte " + std::to_string(begin));
    expected = end;
  }
  if (expected != data_size)
    throw InputError(source, "header", "tensors cover " + std::to_string(expected) + " data bytes but the file holds " +
                                           std::to_string(data_size));
  return layout;
}

}  // namespace gesturegen
