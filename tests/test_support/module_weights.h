#pragma once
// A test network's weights for the runtime under a default source name (network_weights.h).
#include <string>

#include "core/generate/network_weights.h"

namespace gesturegen::test {

inline ModelWeights module_weights(const torch::nn::Module& module, const std::string& source = "test network") {
  return network_weights(module, source);
}

}  // namespace gesturegen::test
