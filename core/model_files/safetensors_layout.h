#pragma once
// The layout of a safetensors file (safetensors.h describes the container), read and checked
// without libtorch: every tensor's dtype, shape and byte range, and the metadata strings. Every
// declared number is checked against the file's real size before anything is allocated, so a
// tensor entry can never ask for more memory than the file holds.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace gesturegen {

struct SafetensorsEntry {
  std::string name;
  std::string dtype;            // "F32", "F64", "F16", "I64", "I32", "U8", "I8" or "BOOL"
  int element_bytes = 0;
  std::vector<int64_t> shape;   // each ≥ 0; their product × element_bytes = end − begin
  uint64_t begin = 0, end = 0;  // byte offsets into the data section
};

struct SafetensorsLayout {
  std::vector<SafetensorsEntry> tensors;  // in the header's (alphabetical) order
  std::map<std::string, std::string> metadata;
  uint64_t data_offset = 0;  // where the data section starts in the file: 8 + header length
};

// "[2, 3, 4]": a tensor's shape in messages (the weight readers name what they found and needed).
std::string shape_text(const std::vector<int64_t>& shape);

// Bytes per element of a dtype name, or 0 for a dtype this reader does not know.
int safetensors_element_bytes(const std::string& dtype);

// `file` is the whole file. Throws InputError naming `source` and the field for a file shorter
// than its header, a header that is not JSON (or longer than 100 MiB), an unknown dtype, a
// shape whose size overflows, offsets outside the data or not matching the shape, tensors that
// overlap or leave holes, or data left over.
SafetensorsLayout parse_safetensors_layout(std::string_view file, const std::string& source);

}  // namespace gesturegen
