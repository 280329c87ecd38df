#pragma once
// A libtorch module's parameters and buffers as the runtime's ModelWeights, under the names a
// model file gives them: how a live network (training's evaluation, the golden tests) hands its
// numbers to the runtime without writing a file.
#include <string>

#include <torch/torch.h>

#include "core/runtime/model_weights.h"

namespace gesturegen {

// Floating tensors become float32 arrays, int64 and int32 ones whole numbers.
ModelWeights network_weights(const torch::nn::Module& module, const std::string& source);

}  // namespace gesturegen
