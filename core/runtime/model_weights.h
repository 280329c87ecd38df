#pragma once
// The tensors of a safetensors file (core/model_files/safetensors_layout.h) as plain float arrays,
// read without libtorch: what the inference runtime builds its networks from. F32, F16 and F64
// tensors become float32; I64 and I32 tensors (a memory's bookkeeping) stay whole numbers. A
// network asks for each tensor by name and shape, and a file that lacks one, or holds it in
// another shape, is refused naming the file and the tensor.
//
// The file stays mapped, and a tensor is converted only when a network first asks for it: a
// generation that reads a few rows of MiniLM's 47 MB word-embedding table, or none of a model's
// training-only tensors, never pays for copying the rest (docs/architecture.md "Reading weights").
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

// A float tensor read a row at a time, from where the file holds it: a float32 row in place, a
// float16 row widened as it is read. For a large table of which a reader takes a few rows (a
// word-embedding table): the float16 MiniLM's 30,522 × 384 table would otherwise be widened whole
// (47 MB) by every process that opens it. Valid while a copy of its weights lives.
class FloatRows {
 public:
  FloatRows() = default;
  FloatRows(const void* data, bool half, int64_t rows, int64_t columns)
      : data_(data), half_(half), rows_(rows), columns_(columns) {}
  int64_t rows() const { return rows_; }
  int64_t columns() const { return columns_; }
  // Writes row `row` (0 … rows − 1, not checked) as `columns` floats.
  void read_row(int64_t row, float* out) const;

 private:
  const void* data_ = nullptr;
  bool half_ = false;
  int64_t rows_ = 0, columns_ = 0;
};

class ModelWeights {
 public:
  ModelWeights();
  // Throws InputError naming the file for a file safetensors_layout.h refuses.
  static ModelWeights read(const std::filesystem::path& path);
  // Arrays made in memory (tests; the networks library hands a live network's state over this way).
  ModelWeights(std::map<std::string, FloatArray> floats, std::map<std::string, WholeNumberArray> whole_numbers,
               std::map<std::string, std::string> metadata, std::string source);

  // The tensor `prefix + name` with exactly `shape`. Throws InputError(source, name, …) when it
  // is missing, holds whole numbers, or has another shape.
  const FloatArray& floats(const std::string& name, const std::vector<int64_t>& shape) const;
  const WholeNumberArray& whole_numbers(const std::string& name, const std::vector<int64_t>& shape) const;
  // The same float tensor's values, row-major, without a copy where the file holds them as
  // aligned float32 (otherwise the converted array's): valid as long as any copy of these
  // weights lives, so a reader that keeps the pointer keeps a copy of the weights too.
  const float* float_data(const std::string& name, const std::vector<int64_t>& shape) const;
  // The same 2-d float tensor as rows read on demand (FloatRows): nothing is converted for a
  // float16 or float32 tensor; another float type is converted whole, as float_data does.
  FloatRows float_rows(const std::string& name, const std::vector<int64_t>& shape) const;
  // A tensor's shape without reading it (empty when absent): for sizes a config does not record.
  std::vector<int64_t> shape_of(const std::string& name) const;
  bool contains(const std::string& name) const;
  // Every tensor's name under the prefix (the prefix left off), sorted: for a reader that refuses
  // a file holding tensors its network does not read.
  std::vector<std::string> names() const;

  // The same weights with `prefix` put before every name asked for ("generator." + …).
  ModelWeights scoped(const std::string& prefix) const;

  // What float_data's pointers point into: a reader that keeps one holds this.
  std::shared_ptr<const void> storage() const { return shared_; }

  const std::map<std::string, std::string>& metadata() const;
  const std::string& source() const;

 private:
  struct Arrays;
  const FloatArray* converted_floats(const std::string& full) const;
  std::shared_ptr<const Arrays> shared_;
  std::string prefix_;
};

}  // namespace gesturegen
