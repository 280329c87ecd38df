#include "retarget/gltf_accessor.h"

#include <cstring>

#include "core/common/input_error.h"

namespace gesturegen {

using nlohmann::json;

namespace {

int component_count(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

int component_bytes(int component_type) {
  switch (component_type) {
    case 5120: case 5121: return 1;  // BYTE, UNSIGNED_BYTE
    case 5122: case 5123: return 2;  // SHORT, UNSIGNED_SHORT
    case 5125: case 5126: return 4;  // UNSIGNED_INT, FLOAT
    default: return 0;
  }
}

template <typename T>
T load(const uint8_t* at) {
  T value;
  std::memcpy(&value, at, sizeof(T));
  return value;  // glTF is little-endian, as is every machine we build for
}

double component_value(const uint8_t* at, int component_type, bool normalized) {
  switch (component_type) {
    case 5120: { const double v = load<int8_t>(at); return normalized ? std::max(v / 127.0, -1.0) : v; }
    case 5121: { const double v = load<uint8_t>(at); return normalized ? v / 255.0 : v; }
    case 5122: { const double v = load<int16_t>(at); return normalized ? std::max(v / 32767.0, -1.0) : v; }
    case 5123: { const double v = load<uint16_t>(at); return normalized ? v / 65535.0 : v; }
    case 5125: return load<uint32_t>(at);
    default: return load<float>(at);
  }
}

}  // namespace

AccessorValues read_accessor(const GltfDocument& document, int index, int expected_components) {
  const json& root = document.json;
  const std::string field = "accessors[" + std::to_string(index) + "]";
  if (!root.contains("accessors") || index < 0 || static_cast<size_t>(index) >= root["accessors"].size())
    throw InputError(document.source, field, "does not exist");
  const json& accessor = root["accessors"][index];
  AccessorValues out;
  out.components = component_count(accessor.value("type", std::string()));
  const int component_type = accessor.value("componentType", 0);
  const int bytes = component_bytes(component_type);
  if (!out.components || !bytes) throw InputError(document.source, field, "has an unknown type or componentType");
  if (expected_components > 0 && out.components != expected_components)
    throw InputError(document.source, field + ".type",
                     "has " + std::to_string(out.components) + " components, expected " +
                         std::to_string(expected_components));
  if (accessor.contains("sparse")) throw InputError(document.source, field, "is sparse, which is not read here");
  const size_t count = accessor.value("count", size_t{0});
  out.values.assign(count * static_cast<size_t>(out.components), 0.0);
  if (!accessor.contains("bufferView")) return out;  // all zeros, as glTF says
  const int view_index = accessor.value("bufferView", -1);
  if (!root.contains("bufferViews") || view_index < 0 || static_cast<size_t>(view_index) >= root["bufferViews"].size())
    throw InputError(document.source, field + ".bufferView", "does not exist");
  const json& view = root["bufferViews"][view_index];
  const int buffer = view.value("buffer", -1);
  if (buffer < 0 || static_cast<size_t>(buffer) >= document.buffers.size())
    throw InputError(document.source, "bufferViews[" + std::to_string(view_index) + "].buffer", "does not exist");
  const std::vector<uint8_t>& data = document.buffers[buffer];
  const size_t view_offset = view.value("byteOffset", size_t{0}), view_length = view.value("byteLength", size_t{0});
  if (view_offset + view_length > data.size())
    throw InputError(document.source, "bufferViews[" + std::to_string(view_index) + "]", "runs past its buffer");
  // Matrix columns of 1- and 2-byte components are 4-byte aligned; MAT4 of floats, the only
  // matrix read here, has no padding.
  const size_t element = static_cast<size_t>(bytes) * out.components;
  const size_t stride = view.value("byteStride", size_t{0}) ? view.value("byteStride", size_t{0}) : element;
  const size_t offset = accessor.value("byteOffset", size_t{0});
  if (count > 0 && offset + stride * (count - 1) + element > view_length)
    throw InputError(document.source, field, "runs past its buffer view");
  const bool normalized = accessor.value("normalized", false);
  const uint8_t* base = data.data() + view_offset + offset;
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < out.components; ++c)
      out.values[i * out.components + c] = component_value(base + i * stride + c * bytes, component_type, normalized);
  return out;
}

}  // namespace gesturegen
