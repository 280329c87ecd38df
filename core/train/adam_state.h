#pragma once
// An Adam optimiser's moments and step counts as named tensors, for checkpoints and --resume:
// PREFIX<i>.exp_avg, .exp_avg_sq and .step for the i-th parameter of its first group.
#include <map>
#include <string>

#include <torch/torch.h>

namespace gesturegen {

void put_adam(std::map<std::string, torch::Tensor>& out, torch::optim::Adam& adam, const std::string& prefix);
// Moments are placed on their parameter's device.
void take_adam(const std::map<std::string, torch::Tensor>& in, torch::optim::Adam& adam, const std::string& prefix);

}  // namespace gesturegen
