#include "core/generate/network_weights.h"

namespace gesturegen {

ModelWeights network_weights(const torch::nn::Module& module, const std::string& source) {
  std::map<std::string, FloatArray> floats;
  std::map<std::string, WholeNumberArray> whole_numbers;
  auto add = [&](const std::string& name, const torch::Tensor& tensor) {
    const torch::Tensor t = tensor.detach().cpu();
    const std::vector<int64_t> shape = t.sizes().vec();
    if (t.scalar_type() == torch::kInt64 || t.scalar_type() == torch::kInt32) {
      const torch::Tensor w = t.to(torch::kInt64).contiguous();
      whole_numbers[name] = {shape, std::vector<int64_t>(w.data_ptr<int64_t>(), w.data_ptr<int64_t>() + w.numel())};
    } else if (t.is_floating_point()) {
      const torch::Tensor f = t.to(torch::kFloat32).contiguous();
      floats[name] = {shape, std::vector<float>(f.data_ptr<float>(), f.data_ptr<float>() + f.numel())};
    }
  };
  for (const auto& p : module.named_parameters()) add(p.key(), p.value());
  for (const auto& b : module.named_buffers()) add(b.key(), b.value());
  return ModelWeights(std::move(floats), std::move(whole_numbers), {}, source);
}

}  // namespace gesturegen
