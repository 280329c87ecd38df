#pragma once
// Where the networks run: `--device cpu|cuda|cuda:N` of train, generate, evaluate and bench.
// Model files hold CPU tensors whatever device wrote them, and load onto any device.
#include <string>

#include <torch/torch.h>

namespace gesturegen {

// "cpu", "cuda" (the first GPU) or "cuda:N". Throws InputError("--device", …) for another
// name, for CUDA when this libtorch has none or sees no GPU, and for a GPU index it lacks.
torch::Device compute_device(const std::string& name);

// The device of a module's first parameter (CPU for a module without any).
torch::Device device_of(torch::nn::Module& module);

}  // namespace gesturegen
