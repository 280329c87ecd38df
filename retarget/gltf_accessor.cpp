#include "retarget/gltf_accessor.h"

#include <cstring>

#include "core/common/input_error.h"
#include "core/common/json_fields.h"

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

int accessor_index(const JsonFields& object, const std::string& key) {
  return int(object.required_integer(key, 0, INT32_MAX));
}

AccessorValues read_accessor(const GltfDocument& document, int index, int expected_components) {
  const JsonFields root(document.json, document.source, "");
  const json& accessors = root.array("accessors");
  const std::string field = "accessors[" + std::to_string(index) + "]";
  if (index < 0 || static_cast<size_t>(index) >= accessors.size()) throw InputError(document.source, field, "does not exist");
  const JsonFields accessor(accessors[size_t(index)], document.source, field);
  AccessorValues out;
  out.components = component_count(accessor.text("type", ""));
  const int component_type = int(accessor.integer("componentType", 0, 0, 1 << 16));
  const int bytes = component_bytes(component_type);
  if (!out.components || !bytes) throw InputError(document.source, field, "has an unknown type or componentType");
  if (expected_components > 0 && out.components != expected_components)
    throw InputError(document.source, field + ".type",
                     "has " + std::to_string(out.components) + " components, expected " +
                         std::to_string(expected_components));
  if (accessor.has("sparse")) throw InputError(document.source, field, "is sparse, which is not read here");
  // Every size below is bounded by a buffer's real length, so none of the sums can overflow.
  constexpr int64_t kMaxBytes = int64_t(1) << 40;
  const size_t count = size_t(accessor.integer("count", 0, 0, kMaxBytes));
  if (!accessor.has("bufferView")) {  // all zeros, as glTF says; a rig's accessors hold far fewer
    constexpr size_t kMaxZeroElements = size_t(1) << 24;
    if (count > kMaxZeroElements)
      throw InputError(document.source, field + ".count", "is " + std::to_string(count) + " with no bufferView behind it");
    out.values.assign(count * static_cast<size_t>(out.components), 0.0);
    return out;
  }
  const json& views = root.array("bufferViews");
  const int64_t view_index = accessor.integer("bufferView", -1, -1, kMaxBytes);
  const std::string view_field = "bufferViews[" + std::to_string(view_index) + "]";
  if (view_index < 0 || static_cast<size_t>(view_index) >= views.size())
    throw InputError(document.source, field + ".bufferView", "does not exist");
  const JsonFields view(views[size_t(view_index)], document.source, view_field);
  const int64_t buffer = view.integer("buffer", -1, -1, kMaxBytes);
  if (buffer < 0 || static_cast<size_t>(buffer) >= document.buffers.size())
    throw InputError(document.source, view.field("buffer"), "does not exist");
  const std::vector<uint8_t>& data = document.buffers[size_t(buffer)];
  const size_t view_offset = size_t(view.integer("byteOffset", 0, 0, kMaxBytes));
  const size_t view_length = size_t(view.integer("byteLength", 0, 0, kMaxBytes));
  if (view_offset + view_length > data.size()) throw InputError(document.source, view_field, "runs past its buffer");
  // Matrix columns of 1- and 2-byte components are 4-byte aligned; MAT4 of floats, the only
  // matrix read here, has no padding.
  const size_t element = static_cast<size_t>(bytes) * out.components;
  const size_t byte_stride = size_t(view.integer("byteStride", 0, 0, 252));  // glTF's own maximum
  const size_t stride = byte_stride ? byte_stride : element;
  const size_t offset = size_t(accessor.integer("byteOffset", 0, 0, kMaxBytes));
  if (count > 0 && (count > view_length || offset + stride * (count - 1) + element > view_length))
    throw InputError(document.source, field, "runs past its buffer view");
  const bool normalized = accessor.boolean("normalized", false);
  out.values.assign(count * static_cast<size_t>(out.components), 0.0);
  const uint8_t* base = data.data() + view_offset + offset;
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < out.components; ++c)
      out.values[i * out.components + c] = component_value(base + i * stride + c * bytes, component_type, normalized);
  return out;
}

}  // namespace gesturegen
