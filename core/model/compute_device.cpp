#include "core/model/compute_device.h"

#include "core/common/input_error.h"
#include "core/common/whole_number.h"

namespace gesturegen {

torch::Device compute_device(const std::string& name) {
  if (name == "cpu") return torch::kCPU;
  int index = 0;
  if (name != "cuda") {
    const std::string prefix = "cuda:";
    const std::optional<int> given = name.rfind(prefix, 0) == 0 ? whole_number(std::string_view(name).substr(prefix.size()))
                                                                : std::nullopt;
    if (!given || *given < 0) throw InputError("--device", "", "is '" + name + "'; use cpu, cuda or cuda:N");
    index = *given;
  }
  if (!torch::cuda::is_available())
    throw InputError("--device", "",
                     "is " + name + " but this libtorch sees no CUDA GPU (it was built without CUDA, or no GPU is "
                     "visible); use cpu, or build gesturegen against a CUDA libtorch (docs/training.md)");
  const int64_t count = static_cast<int64_t>(torch::cuda::device_count());
  if (index >= count)
    throw InputError("--device", "", "is " + name + " but only " + std::to_string(count) + " CUDA GPU(s) are visible");
  return torch::Device(torch::kCUDA, static_cast<torch::DeviceIndex>(index));
}

torch::Device device_of(torch::nn::Module& module) {
  const auto parameters = module.parameters();
  return parameters.empty() ? torch::Device(torch::kCPU) : parameters.front().device();
}

}  // namespace gesturegen
