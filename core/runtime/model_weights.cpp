#include "core/runtime/model_weights.h"

#include <algorithm>
#include <cstring>

#include <Eigen/Core>

#include "core/common/input_error.h"
#include "core/common/mapped_file.h"
#include "core/model_files/safetensors_layout.h"

namespace gesturegen {

namespace {

int64_t element_count(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

// The file's little-endian bytes as float32 (the machines gesturegen runs on are little-endian,
// as safetensors is).
std::vector<float> float_values(const SafetensorsEntry& entry, const char* data) {
  const int64_t n = element_count(entry.shape);
  std::vector<float> out(static_cast<size_t>(n));
  if (entry.dtype == "F32") {
    std::memcpy(out.data(), data, size_t(n) * sizeof(float));
  } else if (entry.dtype == "F16") {
    for (int64_t i = 0; i < n; ++i) {
      uint16_t bits;
      std::memcpy(&bits, data + 2 * i, 2);
      out[size_t(i)] = static_cast<float>(Eigen::half(Eigen::half_impl::raw_uint16_to_half(bits)));
    }
  } else {  // F64
    for (int64_t i = 0; i < n; ++i) {
      double v;
      std::memcpy(&v, data + 8 * i, 8);
      out[size_t(i)] = float(v);
    }
  }
  return out;
}

}  // namespace

ModelWeights::ModelWeights(std::map<std::string, FloatArray> floats, std::map<std::string, WholeNumberArray> whole_numbers,
                           std::map<std::string, std::string> metadata, std::string source) {
  auto arrays = std::make_shared<Arrays>();
  arrays->floats = std::move(floats);
  arrays->whole_numbers = std::move(whole_numbers);
  arrays->metadata = std::move(metadata);
  arrays->source = std::move(source);
  shared_ = std::move(arrays);
}

ModelWeights ModelWeights::read(const std::filesystem::path& path) {
  const MappedFile file(path);
  const std::string source = path.string();
  const SafetensorsLayout layout = parse_safetensors_layout(file.bytes(), source);
  std::map<std::string, FloatArray> floats;
  std::map<std::string, WholeNumberArray> whole_numbers;
  for (const SafetensorsEntry& entry : layout.tensors) {
    const char* data = file.as<char>() + layout.data_offset + entry.begin;
    if (entry.dtype == "F32" || entry.dtype == "F16" || entry.dtype == "F64") {
      floats[entry.name] = FloatArray{entry.shape, float_values(entry, data)};
    } else if (entry.dtype == "I64") {
      WholeNumberArray array{entry.shape, std::vector<int64_t>(size_t(element_count(entry.shape)))};
      std::memcpy(array.values.data(), data, array.values.size() * sizeof(int64_t));
      whole_numbers[entry.name] = std::move(array);
    } else if (entry.dtype == "I32") {
      WholeNumberArray array{entry.shape, std::vector<int64_t>(size_t(element_count(entry.shape)))};
      for (size_t i = 0; i < array.values.size(); ++i) {
        int32_t v;
        std::memcpy(&v, data + 4 * i, 4);
        array.values[i] = v;
      }
      whole_numbers[entry.name] = std::move(array);
    }
    // Other dtypes (U8, BOOL, …) hold nothing a network reads; asking for one says it is missing.
  }
  return ModelWeights(std::move(floats), std::move(whole_numbers), layout.metadata, source);
}

ModelWeights ModelWeights::scoped(const std::string& prefix) const {
  ModelWeights view = *this;
  view.prefix_ = prefix_ + prefix;
  return view;
}

bool ModelWeights::contains(const std::string& name) const {
  const std::string full = prefix_ + name;
  return shared_->floats.count(full) || shared_->whole_numbers.count(full);
}

std::vector<std::string> ModelWeights::names() const {
  std::vector<std::string> found;
  auto take = [&](const auto& arrays) {
    for (auto it = arrays.lower_bound(prefix_); it != arrays.end() && it->first.compare(0, prefix_.size(), prefix_) == 0; ++it)
      found.push_back(it->first.substr(prefix_.size()));
  };
  take(shared_->floats);
  take(shared_->whole_numbers);
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<int64_t> ModelWeights::shape_of(const std::string& name) const {
  const std::string full = prefix_ + name;
  if (auto f = shared_->floats.find(full); f != shared_->floats.end()) return f->second.shape;
  if (auto w = shared_->whole_numbers.find(full); w != shared_->whole_numbers.end()) return w->second.shape;
  return {};
}

const FloatArray& ModelWeights::floats(const std::string& name, const std::vector<int64_t>& shape) const {
  const std::string full = prefix_ + name;
  const auto found = shared_->floats.find(full);
  if (found == shared_->floats.end())
    throw InputError(source(), full,
                     shared_->whole_numbers.count(full) ? "holds whole numbers; the network reads floats here"
                                                        : "is missing: the file does not hold this network's weights");
  if (found->second.shape != shape)
    throw InputError(source(), full, "has shape " + shape_text(found->second.shape) + "; the model config needs " + shape_text(shape));
  return found->second;
}

const WholeNumberArray& ModelWeights::whole_numbers(const std::string& name, const std::vector<int64_t>& shape) const {
  const std::string full = prefix_ + name;
  const auto found = shared_->whole_numbers.find(full);
  if (found == shared_->whole_numbers.end())
    throw InputError(source(), full, "is missing (whole numbers expected)");
  if (found->second.shape != shape)
    throw InputError(source(), full, "has shape " + shape_text(found->second.shape) + "; the model config needs " + shape_text(shape));
  return found->second;
}

}  // namespace gesturegen
