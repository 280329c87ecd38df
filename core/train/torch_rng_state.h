#pragma once
// libtorch's global CPU random generator as a tensor, and back. A checkpoint carries it so a
// resumed run draws the numbers the uninterrupted run would have drawn; the ranks of a
// data-parallel run take rank 0's after its validation (which may draw).
#include <torch/torch.h>

namespace gesturegen {

torch::Tensor torch_rng_state();
void set_torch_rng_state(const torch::Tensor& state);

}  // namespace gesturegen
