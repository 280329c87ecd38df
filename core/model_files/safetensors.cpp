#include "core/model_files/safetensors.h"

#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/mapped_file.h"
#include "core/model_files/safetensors_layout.h"

namespace gesturegen {

namespace {

// The dtype names of the format and libtorch's types (their sizes: safetensors_layout.cpp).
struct DType {
  const char* name;
  torch::ScalarType type;
};
const DType kDTypes[] = {{"F32", torch::kFloat32}, {"F64", torch::kFloat64}, {"F16", torch::kFloat16},
                         {"I64", torch::kInt64},   {"I32", torch::kInt32},   {"U8", torch::kUInt8},
                         {"I8", torch::kInt8},     {"BOOL", torch::kBool}};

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
    const uint64_t size = uint64_t(cpu.numel()) * uint64_t(cpu.element_size());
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
  // Mapped, not read: each tensor's bytes go from the page cache straight into its tensor, the
  // one copy a load makes.
  const MappedFile mapped(path);
  const SafetensorsLayout layout = parse_safetensors_layout(mapped.bytes(), source);
  SafetensorsFile file;
  file.metadata = layout.metadata;
  const char* data = mapped.bytes().data() + layout.data_offset;
  for (const SafetensorsEntry& entry : layout.tensors) {
    const DType* dtype = dtype_named(entry.dtype);
    if (!dtype) throw InputError(source, "header." + entry.name + ".dtype", "is not a supported dtype: " + entry.dtype);
    auto tensor = torch::empty(entry.shape, torch::TensorOptions().dtype(dtype->type));
    if (entry.end > entry.begin) std::memcpy(tensor.data_ptr(), data + entry.begin, entry.end - entry.begin);
    file.tensors[entry.name] = tensor;
  }
  return file;
}

}  // namespace gesturegen
