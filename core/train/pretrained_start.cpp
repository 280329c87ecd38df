#include "core/train/pretrained_start.h"

#include "core/common/input_error.h"
#include "core/model_files/safetensors.h"

namespace gesturegen {

namespace {
std::string shape_text(c10::IntArrayRef sizes) {
  std::string text = "[";
  for (size_t i = 0; i < sizes.size(); ++i) text += (i ? ", " : "") + std::to_string(sizes[i]);
  return text + "]";
}
}  // namespace

int64_t load_pretrained_part(torch::nn::Module& part, const std::string& prefix, const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw InputError(file.string(), "", "pretrained weights file does not exist");
  const SafetensorsFile weights = read_safetensors(file);
  torch::NoGradGuard no_grad;
  int64_t copied = 0;
  auto copy = [&](const std::string& name, torch::Tensor& target) {
    auto it = weights.tensors.find(prefix + name);
    if (it == weights.tensors.end()) it = weights.tensors.find(name);
    if (it == weights.tensors.end())
      throw InputError(file.string(), prefix + name, "is missing: the file holds no tensor for this part of the network");
    if (it->second.sizes() != target.sizes())
      throw InputError(file.string(), it->first,
                       "has shape " + shape_text(it->second.sizes()) + " but the config's network needs " +
                           shape_text(target.sizes()) + " (another backbone size?)");
    target.copy_(it->second.to(target.dtype()));
    ++copied;
  };
  for (auto& item : part.named_parameters()) copy(item.key(), item.value());
  for (auto& item : part.named_buffers()) copy(item.key(), item.value());
  return copied;
}

}  // namespace gesturegen
