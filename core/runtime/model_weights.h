#pragma once
// The tensors of a safetensors file (core/model_files/safetensors_layout.h) as plain float arrays,
// read without libtorch: what the inference runtime builds its networks from. F32, F16 and F64
// tensors become float32; I64 and I32 tensors (a memory's bookkeeping) stay whole numbers. A
// network asks for each tensor by name and shape, and a file that lacks one, or holds it in
// another shape, is refused naming the file and the tensor.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/model_files/safetensors_layout.h"  // shape_text, for messages

namespace gesturegen {

struct FloatArray {
  std::vector<int64_t> shape;
  std::vector<float> values;  // row-major (the file's order)
};

struct WholeNumberArray {
  std::vector<int64_t> shape;
  std::vector<int64_t> values;
};

class ModelWeights {
 public:
  ModelWeights() = default;
  // Throws InputError naming the file for a file safetensors_layout.h refuses.
  static ModelWeights read(const std::filesystem::path& path);
  // Arrays made in memory (tests; the networks library hands a live network's state over this way).
  ModelWeights(std::map<std::string, FloatArray> floats, std::map<std::string, WholeNumberArray> whole_numbers,
               std::map<std::string, std::string> metadata, std::string source);

  // The tensor `prefix + name` with exactly `shape`. Throws InputError(source, name, …) when it
  // is missing, holds whole numbers, or has another shape.
  const FloatArray& floats(const std::string& name, const std::vector<int64_t>& shape) const;
  const WholeNumberArray& whole_numbers(const std::string& name, const std::vector<int64_t>& shape) const;
  // A tensor's shape without reading it (empty when absent): for sizes a config does not record.
  std::vector<int64_t> shape_of(const std::string& name) const;
  bool contains(const std::string& name) const;
  // Every tensor's name under the prefix (the prefix left off), sorted: for a reader that refuses
  // a file holding tensors its network does not read.
  std::vector<std::string> names() const;

  // The same weights with `prefix` put before every name asked for ("generator." + …).
  ModelWeights scoped(const std::string& prefix) const;

  const std::map<std::string, std::string>& metadata() const { return shared_->metadata; }
  const std::string& source() const { return shared_->source; }

 private:
  struct Arrays {
    std::map<std::string, FloatArray> floats;
    std::map<std::string, WholeNumberArray> whole_numbers;
    std::map<std::string, std::string> metadata;
    std::string source;
  };
  std::shared_ptr<const Arrays> shared_ = std::make_shared<Arrays>();
  std::string prefix_;
};

}  // namespace gesturegen
