#pragma once
// Model checkpoints (DESIGN §7): one safetensors file holding every tensor of a GestureNetwork
// (weights, BatchNorm statistics, the dictionary's keys/values/ages) and, for resuming, the
// optimisers' and RNGs' state under "training.". Its __metadata__ carries:
//   format "gesturegen-checkpoint", format_version "1", skeleton "ted10", frame "dataset",
//   normalisation (JSON: mean_dir_vec the model's poses are relative to), model_config (JSON),
//   provenance (JSON: data set, command, time), training_state (JSON: stage, epoch, step, RNGs).
// Loading checks all of it and every tensor's name, dtype and shape; a file of another format
// version, skeleton, normalisation or architecture is refused with an InputError naming the file
// and the field. Model files are data: loading runs no code.
#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "core/model/gesture_network.h"
#include "core/model_files/checkpoint_metadata.h"

namespace gesturegen {

struct CheckpointExtras {
  nlohmann::json provenance = nlohmann::json::object();
  nlohmann::json training_state = nlohmann::json::object();
  std::map<std::string, torch::Tensor> training_tensors;  // resume-only (optimisers, RNG); names start with "training."
  std::map<std::string, torch::Tensor> inference_tensors;  // generation-only tables; names start with kInferenceTensorPrefix
};

// Every parameter and buffer of the network under its checkpoint name; the tensors share the
// network's storage.
std::map<std::string, torch::Tensor> network_tensors(GestureNetwork& network);

void save_checkpoint(const std::filesystem::path& path, GestureNetwork& network, const CheckpointExtras& extras = {});

struct LoadedCheckpoint {
  GestureNetwork network{nullptr};
  CheckpointExtras extras;
};

// Builds the network from the file's own config, fills it and moves it to `device` (files hold
// CPU tensors, whatever device trained them).
LoadedCheckpoint load_checkpoint(const std::filesystem::path& path, torch::Device device = torch::kCPU);

// Fills an existing network; refuses a file whose architecture differs from network's config.
CheckpointExtras load_checkpoint_into(const std::filesystem::path& path, GestureNetwork& network);

}  // namespace gesturegen
