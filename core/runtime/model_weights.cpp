#include "core/runtime/model_weights.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include <Eigen/Core>
#if defined(__x86_64__)
#include <cpuid.h>
#include <immintrin.h>
#endif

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

void widen_halves_portably(const char* data, int64_t n, float* out) {
  for (int64_t i = 0; i < n; ++i) {
    uint16_t bits;
    std::memcpy(&bits, data + 2 * i, 2);
    out[i] = static_cast<float>(Eigen::half(Eigen::half_impl::raw_uint16_to_half(bits)));
  }
}

#if defined(__x86_64__)
// The CPU's own conversion (F16C, on nearly every x86-64 CPU since 2012), eight values an
// instruction: the float16 MiniLM's 10.6 M layer weights in 6 ms instead of 20. Both
// conversions are exact.
__attribute__((target("avx,f16c"))) void widen_halves_f16c(const char* data, int64_t n, float* out) {
  const int64_t whole = n - n % 8;
  for (int64_t i = 0; i < whole; i += 8)
    _mm256_storeu_ps(out + i, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(data + 2 * i))));
  widen_halves_portably(data + 2 * whole, n - whole, out + whole);
}
#endif

// n little-endian float16 values from `data` as float32. The build targets the baseline x86-64,
// so the faster conversion is chosen when the CPU running it has one.
void widen_halves(const char* data, int64_t n, float* out) {
#if defined(__x86_64__)
  // F16C from CPUID leaf 1 (clang 14's __builtin_cpu_supports does not know "f16c"); "avx" also
  // asks whether the system saves the registers it uses.
  static const bool has_f16c = [] {
    unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
    return __builtin_cpu_supports("avx") && __get_cpuid(1, &eax, &ebx, &ecx, &edx) && (ecx & bit_F16C) != 0;
  }();
  if (has_f16c) return widen_halves_f16c(data, n, out);
#endif
  widen_halves_portably(data, n, out);
}

// The file's little-endian bytes as float32 (the machines gesturegen runs on are little-endian,
// as safetensors is).
std::vector<float> float_values(const SafetensorsEntry& entry, const char* data) {
  const int64_t n = element_count(entry.shape);
  std::vector<float> out(static_cast<size_t>(n));
  if (entry.dtype == "F32") {
    std::memcpy(out.data(), data, size_t(n) * sizeof(float));
  } else if (entry.dtype == "F16") {
    widen_halves(data, n, out.data());
  } else {  // F64
    for (int64_t i = 0; i < n; ++i) {
      double v;
      std::memcpy(&v, data + 8 * i, 8);
      out[size_t(i)] = float(v);
    }
  }
  return out;
}

WholeNumberArray whole_number_values(const SafetensorsEntry& entry, const char* data) {
  WholeNumberArray array{entry.shape, std::vector<int64_t>(size_t(element_count(entry.shape)))};
  if (entry.dtype == "I64") {
    std::memcpy(array.values.data(), data, array.values.size() * sizeof(int64_t));
  } else {  // I32
    for (size_t i = 0; i < array.values.size(); ++i) {
      int32_t v;
      std::memcpy(&v, data + 4 * i, 4);
      array.values[i] = v;
    }
  }
  return array;
}

bool holds_floats(const std::string& dtype) { return dtype == "F32" || dtype == "F16" || dtype == "F64"; }
bool holds_whole_numbers(const std::string& dtype) { return dtype == "I64" || dtype == "I32"; }

}  // namespace

struct ModelWeights::Arrays {
  std::shared_ptr<const MappedFile> file;  // null for arrays made in memory
  const char* data_section = nullptr;
  // The file's float and whole-number tensors; other dtypes (U8, BOOL, …) hold nothing a network
  // reads, and asking for one says it is missing.
  std::map<std::string, SafetensorsEntry> stored;
  std::map<std::string, std::string> metadata;
  std::string source;
  // Arrays made in memory, and the file's tensors once converted (on first request, under
  // `mutex`). Entries are never erased, so a reference handed out stays valid.
  mutable std::mutex mutex;
  mutable std::map<std::string, FloatArray> floats;
  mutable std::map<std::string, WholeNumberArray> whole_numbers;

  const SafetensorsEntry* entry(const std::string& full) const {
    const auto found = stored.find(full);
    return found == stored.end() ? nullptr : &found->second;
  }
  bool is_floats(const std::string& full) const {
    const SafetensorsEntry* e = entry(full);
    return e ? holds_floats(e->dtype) : floats.count(full) > 0;
  }
  bool is_whole_numbers(const std::string& full) const {
    const SafetensorsEntry* e = entry(full);
    return e ? holds_whole_numbers(e->dtype) : whole_numbers.count(full) > 0;
  }

  // The array `full` of `arrays` (the caller checked it is of that kind), converted from the
  // file by `convert` on first request; refused by name when it is not of `shape`. Under `mutex`.
  template <typename Array, typename Convert>
  const Array& converted(std::map<std::string, Array>& arrays, const std::string& full,
                         const std::vector<int64_t>& shape, Convert convert) const {
    const SafetensorsEntry* e = entry(full);
    auto found = arrays.find(full);
    const std::vector<int64_t>& held = e ? e->shape : found->second.shape;
    if (held != shape)
      throw InputError(source, full, "has shape " + shape_text(held) + "; the model config needs " + shape_text(shape));
    if (found == arrays.end()) found = arrays.emplace(full, convert(*e, data_section + e->begin)).first;
    return found->second;
  }
};

ModelWeights::ModelWeights() : shared_(std::make_shared<Arrays>()) {}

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
  auto arrays = std::make_shared<Arrays>();
  arrays->file = std::make_shared<const MappedFile>(path);
  arrays->source = path.string();
  const SafetensorsLayout layout = parse_safetensors_layout(arrays->file->bytes(), arrays->source);
  arrays->data_section = arrays->file->as<char>() + layout.data_offset;
  for (const SafetensorsEntry& entry : layout.tensors)
    if (holds_floats(entry.dtype) || holds_whole_numbers(entry.dtype)) arrays->stored.emplace(entry.name, entry);
  arrays->metadata = layout.metadata;
  ModelWeights weights;
  weights.shared_ = std::move(arrays);
  return weights;
}

const std::map<std::string, std::string>& ModelWeights::metadata() const { return shared_->metadata; }
const std::string& ModelWeights::source() const { return shared_->source; }

ModelWeights ModelWeights::scoped(const std::string& prefix) const {
  ModelWeights view = *this;
  view.prefix_ = prefix_ + prefix;
  return view;
}

bool ModelWeights::contains(const std::string& name) const {
  const std::string full = prefix_ + name;
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  return shared_->is_floats(full) || shared_->is_whole_numbers(full);
}

std::vector<std::string> ModelWeights::names() const {
  std::vector<std::string> found;
  auto take = [&](const auto& arrays) {
    for (auto it = arrays.lower_bound(prefix_); it != arrays.end() && it->first.compare(0, prefix_.size(), prefix_) == 0; ++it)
      found.push_back(it->first.substr(prefix_.size()));
  };
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  take(shared_->stored);
  take(shared_->floats);
  take(shared_->whole_numbers);
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());  // converted tensors are listed twice
  return found;
}

std::vector<int64_t> ModelWeights::shape_of(const std::string& name) const {
  const std::string full = prefix_ + name;
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  if (const SafetensorsEntry* e = shared_->entry(full)) return e->shape;
  if (auto f = shared_->floats.find(full); f != shared_->floats.end()) return f->second.shape;
  if (auto w = shared_->whole_numbers.find(full); w != shared_->whole_numbers.end()) return w->second.shape;
  return {};
}

const FloatArray& ModelWeights::floats(const std::string& name, const std::vector<int64_t>& shape) const {
  const std::string full = prefix_ + name;
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  if (!shared_->is_floats(full))
    throw InputError(source(), full,
                     shared_->is_whole_numbers(full) ? "holds whole numbers; the network reads floats here"
                                                     : "is missing: the file does not hold this network's weights");
  return shared_->converted(shared_->floats, full, shape, [](const SafetensorsEntry& e, const char* data) {
    return FloatArray{e.shape, float_values(e, data)};
  });
}

const float* ModelWeights::float_data(const std::string& name, const std::vector<int64_t>& shape) const {
  const std::string full = prefix_ + name;
  {
    const std::lock_guard<std::mutex> lock(shared_->mutex);
    const SafetensorsEntry* e = shared_->entry(full);
    const char* bytes = e ? shared_->data_section + e->begin : nullptr;
    if (e && e->dtype == "F32" && e->shape == shape && reinterpret_cast<uintptr_t>(bytes) % alignof(float) == 0)
      return reinterpret_cast<const float*>(bytes);
  }
  return floats(name, shape).values.data();  // converted (and the errors named)
}

void FloatRows::read_row(int64_t row, float* out) const {
  const char* bytes = static_cast<const char*>(data_) + row * columns_ * (half_ ? 2 : int64_t(sizeof(float)));
  if (half_)
    widen_halves(bytes, columns_, out);
  else
    std::memcpy(out, bytes, size_t(columns_) * sizeof(float));
}

FloatRows ModelWeights::float_rows(const std::string& name, const std::vector<int64_t>& shape) const {
  if (shape.size() != 2) throw std::logic_error("ModelWeights::float_rows: a table of rows is 2-d");
  const std::string full = prefix_ + name;
  {
    const std::lock_guard<std::mutex> lock(shared_->mutex);
    const SafetensorsEntry* e = shared_->entry(full);
    if (e && (e->dtype == "F16" || e->dtype == "F32") && e->shape == shape)
      return {shared_->data_section + e->begin, e->dtype == "F16", shape[0], shape[1]};
  }
  return {float_data(name, shape), false, shape[0], shape[1]};  // converted (and the errors named)
}

const WholeNumberArray& ModelWeights::whole_numbers(const std::string& name, const std::vector<int64_t>& shape) const {
  const std::string full = prefix_ + name;
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  if (!shared_->is_whole_numbers(full)) throw InputError(source(), full, "is missing (whole numbers expected)");
  return shared_->converted(shared_->whole_numbers, full, shape, whole_number_values);
}

}  // namespace gesturegen
