#pragma once
// The shape of the paper's text encoder (all-MiniLM-L6-v2, a BERT sentence transformer), read
// from its Hugging Face config.json: torch-free, so the libtorch encoder
// (core/model/minilm_encoder.h) and the runtime's (core/runtime/minilm_encoder.h) build the same
// network from one reading of the file.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace gesturegen {

struct MiniLmConfig {
  int64_t vocab_size = 30522;
  int64_t hidden = 384;
  int64_t layers = 6;
  int64_t heads = 12;
  int64_t intermediate = 1536;
  int64_t max_positions = 512;
  int64_t type_vocab = 2;
  double layer_norm_eps = 1e-12;

  // From the model's config.json (hidden_size, num_hidden_layers, …); refuses an activation,
  // position embedding or model type the forward pass does not implement.
  static MiniLmConfig from_json(const nlohmann::json& config, const std::string& source);
};

}  // namespace gesturegen
