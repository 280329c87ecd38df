#include "core/model/minilm_config.h"

#include "core/common/input_error.h"
#include "core/common/json_fields.h"

namespace gesturegen {

MiniLmConfig MiniLmConfig::from_json(const nlohmann::json& j, const std::string& source) {
  const JsonFields fields(j, source, "config");
  auto text = [&](const char* key, const char* expected) {
    const std::string value = fields.text(key, expected);
    if (value != expected)
      throw InputError(source, std::string("config.") + key, "is \"" + value + "\"; the encoder implements \"" + expected + "\"");
  };
  text("model_type", "bert");
  text("hidden_act", "gelu");
  text("position_embedding_type", "absolute");
  MiniLmConfig c;
  auto count = [&](const char* key, int64_t& target) {
    if (!j.contains(key)) return;
    if (!j.at(key).is_number_integer() || j.at(key).get<int64_t>() < 1)
      throw InputError(source, std::string("config.") + key, "must be a positive whole number");
    target = j.at(key).get<int64_t>();
  };
  count("vocab_size", c.vocab_size);
  count("hidden_size", c.hidden);
  count("num_hidden_layers", c.layers);
  count("num_attention_heads", c.heads);
  count("intermediate_size", c.intermediate);
  count("max_position_embeddings", c.max_positions);
  count("type_vocab_size", c.type_vocab);
  if (j.contains("layer_norm_eps")) {
    if (!j.at("layer_norm_eps").is_number() || !(j.at("layer_norm_eps").get<double>() > 0))
      throw InputError(source, "config.layer_norm_eps", "must be a positive number");
    c.layer_norm_eps = j.at("layer_norm_eps").get<double>();
  }
  if (c.hidden % c.heads != 0)
    throw InputError(source, "config.num_attention_heads", "must divide hidden_size (" + std::to_string(c.hidden) + ")");
  return c;
}

}  // namespace gesturegen
