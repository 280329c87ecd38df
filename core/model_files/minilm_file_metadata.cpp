#include "core/model_files/minilm_file_metadata.h"

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_file.h"
#include "core/common/json_known_keys.h"
#include "core/model_files/safetensors_layout.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

namespace {

using Metadata = std::map<std::string, std::string>;

const std::string& metadata_text(const Metadata& metadata, const std::string& source, const std::string& key) {
  const auto it = metadata.find(key);
  if (it == metadata.end())
    throw InputError(source, "__metadata__." + key, "is missing: not a gesturegen text-encoder file (scripts/convert_minilm.py)");
  return it->second;
}

nlohmann::json metadata_json(const Metadata& metadata, const std::string& source, const std::string& key) {
  return parse_json_text(metadata_text(metadata, source, key), source, "__metadata__." + key);
}

int metadata_count(const Metadata& metadata, const std::string& source, const std::string& key) {
  const std::string& text = metadata_text(metadata, source, key);
  try {
    size_t used = 0;
    const int value = std::stoi(text, &used);
    if (used == text.size() && value > 0) return value;
  } catch (const std::exception&) {
  }
  throw InputError(source, "__metadata__." + key, "must be a positive whole number, got \"" + text + "\"");
}

void check_tensor_shapes(const std::map<std::string, std::vector<int64_t>>& file_shapes, const MiniLmConfig& config,
                         const std::string& source) {
  const auto expected = minilm_tensor_shapes(config);
  for (const auto& [name, shape] : expected) {
    const auto found = file_shapes.find(name);
    if (found == file_shapes.end()) throw InputError(source, "header." + name, "is missing");
    if (found->second != shape)
      throw InputError(source, "header." + name + ".shape",
                       "is " + shape_text(found->second) + " but the model needs " + shape_text(shape));
  }
  for (const auto& [name, shape] : file_shapes)
    if (!expected.count(name)) throw InputError(source, "header." + name, "is not a tensor of the MiniLM encoder");
}

}  // namespace

MiniLmFileMetadata read_minilm_header(const Metadata& metadata, const std::map<std::string, std::vector<int64_t>>& tensor_shapes,
                                      const std::string& source) {
  check_format(JsonFields(nlohmann::json(metadata), source, "__metadata__"), kTextEncoderFormat, 1, {"format_version"});
  // Every key scripts/convert_minilm.py has written (source_sha256 since its second version). The
  // JSON held in config and tokenizer_config is Hugging Face's, whose extras are legal.
  refuse_unknown_keys(nlohmann::json(metadata),
                      {"format", "format_version", "model", "licence", "source", "source_sha256", "pooling", "normalise",
                       "max_seq_length", "max_input_chars_per_word", "config", "tokenizer_config", "vocab", "dtype"},
                      source, "__metadata__");
  if (metadata_text(metadata, source, "pooling") != "mean" || metadata_text(metadata, source, "normalise") != "l2")
    throw InputError(source, "__metadata__.pooling", "the encoder implements mean pooling with L2 normalisation only");

  MiniLmFileMetadata out;
  out.model = metadata_text(metadata, source, "model");
  out.licence = metadata_text(metadata, source, "licence");
  out.source = metadata_text(metadata, source, "source");
  out.dtype = metadata_text(metadata, source, "dtype");
  out.config = MiniLmConfig::from_json(metadata_json(metadata, source, "config"), source);
  // The featurisers hand each embedding on as a TextFeature: another width cannot be read.
  if (out.config.hidden != kTextFeatureDims)
    throw InputError(source, "config.hidden_size", "is " + std::to_string(out.config.hidden) + "; gesturegen's text features are " +
                                                       std::to_string(kTextFeatureDims) + "-d");
  const WordPieceSettings settings = WordPieceTokenizer::settings_from_config(
      metadata_json(metadata, source, "tokenizer_config"), metadata_count(metadata, source, "max_seq_length"),
      metadata_count(metadata, source, "max_input_chars_per_word"), source);
  out.tokenizer = std::make_shared<WordPieceTokenizer>(metadata_text(metadata, source, "vocab"), settings, source);
  if (out.tokenizer->vocabulary_size() != out.config.vocab_size)
    throw InputError(source, "__metadata__.vocab", "has " + std::to_string(out.tokenizer->vocabulary_size()) +
                                                       " pieces but config.vocab_size is " + std::to_string(out.config.vocab_size));
  if (settings.max_length > out.config.max_positions)
    throw InputError(source, "__metadata__.max_seq_length",
                     "exceeds the model's " + std::to_string(out.config.max_positions) + " positions");
  check_tensor_shapes(tensor_shapes, out.config, source);
  return out;
}

std::map<std::string, std::vector<int64_t>> minilm_tensor_shapes(const MiniLmConfig& c) {
  const int64_t h = c.hidden;
  std::map<std::string, std::vector<int64_t>> shapes = {
      {"embeddings.word_embeddings.weight", {c.vocab_size, h}},
      {"embeddings.position_embeddings.weight", {c.max_positions, h}},
      {"embeddings.token_type_embeddings.weight", {c.type_vocab, h}},
      {"embeddings.LayerNorm.weight", {h}},
      {"embeddings.LayerNorm.bias", {h}},
  };
  auto linear = [&](const std::string& name, int64_t in, int64_t out) {
    shapes[name + ".weight"] = {out, in};
    shapes[name + ".bias"] = {out};
  };
  auto norm = [&](const std::string& name) { shapes[name + ".weight"] = shapes[name + ".bias"] = {h}; };
  for (int64_t i = 0; i < c.layers; ++i) {
    const std::string layer = "encoder.layer." + std::to_string(i);
    linear(layer + ".attention.self.query", h, h);
    linear(layer + ".attention.self.key", h, h);
    linear(layer + ".attention.self.value", h, h);
    linear(layer + ".attention.output.dense", h, h);
    norm(layer + ".attention.output.LayerNorm");
    linear(layer + ".intermediate.dense", h, c.intermediate);
    linear(layer + ".output.dense", c.intermediate, h);
    norm(layer + ".output.LayerNorm");
  }
  return shapes;
}

}  // namespace gesturegen
