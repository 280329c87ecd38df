#pragma once
// The safetensors container (https://huggingface.co/docs/safetensors), written and read here
// without a third-party library: 8-byte little-endian header length N, N bytes of JSON
//   {"<name>": {"dtype": "F32"|"I64"|…, "shape": [...], "data_offsets": [begin, end]}, …,
//    "__metadata__": {"<key>": "<string>", …}}
// padded with spaces to a multiple of 8, then the raw little-endian tensor bytes, offsets relative
// to the end of the header, packed without holes. Metadata values are strings (as the format
// requires); structured values are stored as JSON text. Reading is pure data: no code runs.
#include <filesystem>
#include <map>
#include <string>

#include <torch/torch.h>

namespace gesturegen {

struct SafetensorsFile {
  std::map<std::string, torch::Tensor> tensors;        // CPU, contiguous
  std::map<std::string, std::string> metadata;
};

// Written atomically (temp file + rename). Tensors are moved to the CPU and made contiguous.
void write_safetensors(const std::filesystem::path& path, const SafetensorsFile& file);

// Throws InputError naming the file and the field for a truncated file, a header that is not
// JSON, an unknown dtype, offsets that run outside the data or do not match the shape, or holes.
SafetensorsFile read_safetensors(const std::filesystem::path& path);

}  // namespace gesturegen
