#pragma once
// evaluation.h for a network already in memory (the trainer's per-epoch validation uses it).
#include "core/model/gesture_network.h"
#include "core/train/evaluation.h"

namespace gesturegen {

// feature_network: whose pose autoencoder gives FGD's latents (nullptr: network's own).
// data_folder names the dataset in error messages.
EvaluationReport evaluate_network(GestureNetwork& network, const Dataset& data, const std::filesystem::path& data_folder,
                                  const EvaluationOptions& options, GestureNetwork* feature_network = nullptr);

}  // namespace gesturegen
