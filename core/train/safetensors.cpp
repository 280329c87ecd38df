#include "core/train/safetensors.h"

#include <algorithm>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"

namespace gesturegen {

namespace {

struct DType {
  const char* name;
  torch::ScalarType type;
  int64_t bytes;
};
const DType kDTypes[] = {{"F32", torch::kFloat32, 4}, {"F64", torch::kFloat64, 8}, {"F16", torch::kFloat16, 2},
                         {"I64", torch::kInt64, 8},   {"I32", torch::kInt32, 4},   {"U8", torch::kUInt8, 1},
                         {"I8", torch::kInt8, 1},     {"BOOL", torch::kBool, 1}};

const DType* dtype_of(torch::ScalarType type) {
  for (const auto& d : kDTypes) if (d.type == type) return &d;
  return nullptr;
}
const DType* dtype_named(const std::string& name) {
  for (const auto& d : kDTypes) if (name == d.name) return &d;
  return nullptr;
}

void put_u64_le(std::string& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(char((v >> (8 * i)) & 0xff));
}

}  // namespace

void write_safetensors(const std::filesystem::path& path, const SafetensorsFile& file) {
  nlohmann::json header = nlohmann::json::object();
  std::vector<torch::Tensor> ordered;
  uint64_t offset = 0;
  for (const auto& [name, tensor] : file.tensors) {
    const DType* dtype = dtype_of(tensor.scalar_type());
    if (!dtype) throw std::invalid_argument("safetensors: tensor " + name + " has an unsupported dtype");
    auto cpu = tensor.detach().to(torch::kCPU).contiguous();
    const uint64_t size = uint64_t(cpu.numel()) * dtype->bytes;
    header[name] = {{"dtype", dtype->name}, {"shape", cpu.sizes().vec()}, {"data_offsets", {offset, offset + size}}};
    offset += size;
    ordered.push_back(cpu);
  }
  nlohmann::json metadata = nlohmann::json::object();
  for (const auto& [key, value] : file.metadata) metadata[key] = value;
  header["__metadata__"] = metadata;
  std::string header_text = header.dump();
  while ((header_text.size() + 8) % 8 != 0) header_text.push_back(' ');
  write_file_atomically(path, [&](const std::filesystem::path& temp) {
    std::ofstream out(temp, std::ios::binary);
    std::string prefix;
    put_u64_le(prefix, header_text.size());
    out.write(prefix.data(), 8);
    out.write(header_text.data(), std::streamsize(header_text.size()));
    // This writer assumes a little-endian host, as every platform libtorch supports is.
    for (const auto& t : ordered)
      out.write(static_cast<const char*>(t.data_ptr()), std::streamsize(t.numel() * t.element_size()));
    out.flush();
    if (!out) throw std::runtime_error("could not write " + temp.string());
  });
}

SafetensorsFile read_safetensors(const std::filesystem::path& path) {
  const std::string source = path.string();
  const std::string bytes = read_whole_file(path);
  if (bytes.size() < 8) throw InputError(source, "header length", "file is shorter than 8 bytes: not a safetensors file");
  uint64_t header_size = 0;
  for (int i = 0; i < 8; ++i) header_size |= uint64_t(uint8_t(bytes[i])) << (8 * i);
  if (header_size > bytes.size() - 8 || header_size > (100u << 20))
    throw InputError(source, "header length", "says " + std::to_string(header_size) +
                                                  " bytes but the file has " + std::to_string(bytes.size()) +
                                                  ": truncated or not a safetensors file");
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(bytes.substr(8, header_size));
  } catch (const nlohmann::json::parse_error& error) {
    throw InputError(source, "header", std::string("is not valid JSON: ") + error.what());
  }
  if (!header.is_object()) throw InputError(source, "header", "must be a JSON object");
  const uint64_t data_start = 8 + header_size, data_size = bytes.size() - data_start;
  SafetensorsFile file;
  std::vector<std::pair<uint64_t, uint64_t>> ranges;
  for (const auto& [name, entry] : header.items()) {
    if (name == "__metadata__") {
      if (!entry.is_object()) throw InputError(source, "__metadata__", "must be an object of strings");
      for (const auto& [key, value] : entry.items()) {
        if (!value.is_string()) throw InputError(source, "__metadata__." + key, "must be a string");
        file.metadata[key] = value.get<std::string>();
      }
      continue;
    }
    const std::string field = "header." + name;
    if (!entry.is_object() || !entry.contains("dtype") || !entry.contains("shape") || !entry.contains("data_offsets"))
      throw InputError(source, field, "needs dtype, shape and data_offsets");
    const DType* dtype = entry["dtype"].is_string() ? dtype_named(entry["dtype"].get<std::string>()) : nullptr;
    if (!dtype) throw InputError(source, field + ".dtype", "is not a supported dtype: " + entry["dtype"].dump());
    std::vector<int64_t> shape;
    int64_t count = 1;
    if (!entry["shape"].is_array()) throw InputError(source, field + ".shape", "must be a list");
    for (const auto& s : entry["shape"]) {
      if (!s.is_number_unsigned() && !(s.is_number_integer() && s.get<int64_t>() >= 0))
        throw InputError(source, field + ".shape", "must hold non-negative integers");
      shape.push_back(s.get<int64_t>());
      count *= shape.back();
    }
    const auto& offsets = entry["data_offsets"];
    if (!offsets.is_array() || offsets.size() != 2 || !offsets[0].is_number_unsigned() || !offsets[1].is_number_unsigned())
      throw InputError(source, field + ".data_offsets", "must be [begin, end] byte offsets");
    const uint64_t begin = offsets[0].get<uint64_t>(), end = offsets[1].get<uint64_t>();
    if (begin > end || end > data_size)
      throw InputError(source, field + ".data_offsets", "runs outside the file's " + std::to_string(data_size) + " data bytes");
    if (end - begin != uint64_t(count * dtype->bytes))
      throw InputError(source, field + ".data_offsets", "cover " + std::to_string(end - begin) +
                                                            " bytes but the shape needs " + std::to_string(count * dtype->bytes));
    ranges.push_back({begin, end});
    auto tensor = torch::empty(shape, torch::TensorOptions().dtype(dtype->type));
    if (end > begin) std::memcpy(tensor.data_ptr(), bytes.data() + data_start + begin, end - begin);
    file.tensors[name] = tensor;
  }
  std::sort(ranges.begin(), ranges.end());
  uint64_t expected = 0;
  for (const auto& [begin, end] : ranges) {
    if (begin != expected) throw InputError(source, "header", "tensor data overlaps or leaves a hole at byte " + std::to_string(begin));
    expected = end;
  }
  if (expected != data_size) throw InputError(source, "header", "tensors cover " + std::to_string(expected) +
                                                                  " data bytes but the file holds " + std::to_string(data_size));
  return file;
}

}  // namespace gesturegen
