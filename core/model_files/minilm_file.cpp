#include "core/model_files/minilm_file.h"

#include <set>

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_file.h"
#include "core/common/json_known_keys.h"
#include "core/model_files/safetensors.h"

namespace gesturegen {

namespace {

const std::string& metadata(const SafetensorsFile& file, const std::string& source, const std::string& key) {
  const auto it = file.metadata.find(key);
  if (it == file.metadata.end())
    throw InputError(source, "__metadata__." + key, "is missing: not a gesturegen text-encoder file (scripts/convert_minilm.py)");
  return it->second;
}

nlohmann::json metadata_json(const SafetensorsFile& file, const std::string& source, const std::string& key) {
  return parse_json_text(metadata(file, source, key), source, "__metadata__." + key);
}

int metadata_count(const SafetensorsFile& file, const std::string& source, const std::string& key) {
  const std::string& text = metadata(file, source, key);
  try {
    size_t used = 0;
    const int value = std::stoi(text, &used);
    if (used == text.size() && value > 0) return value;
  } catch (const std::exception&) {
  }
  throw InputError(source, "__metadata__." + key, "must be a positive whole number, got \"" + text + "\"");
}

}  // namespace

MiniLmFile load_minilm_file(const std::filesystem::path& path) {
  const std::string source = path.string();
  if (!std::filesystem::is_regular_file(path)) throw InputError(source, "", "MiniLM weights file does not exist");
  SafetensorsFile file = read_safetensors(path);
  check_format(JsonFields(nlohmann::json(file.metadata), source, "__metadata__"), kTextEncoderFormat, 1, {"format_version"});
  // Every key scripts/convert_minilm.py has written (source_sha256 since its second version). The
  // JSON held in config and tokenizer_config is Hugging Face's, whose extras are legal.
  refuse_unknown_keys(nlohmann::json(file.metadata),
                      {"format", "format_version", "model", "licence", "source", "source_sha256", "pooling", "normalise",
                       "max_seq_length", "max_input_chars_per_word", "config", "tokenizer_config", "vocab", "dtype"},
                      source, "__metadata__");
  if (metadata(file, source, "pooling") != "mean" || metadata(file, source, "normalise") != "l2")
    throw InputError(source, "__metadata__.pooling", "the encoder implements mean pooling with L2 normalisation only");

  MiniLmFile out;
  out.path = path;
  out.model = metadata(file, source, "model");
  out.licence = metadata(file, source, "licence");
  out.source = metadata(file, source, "source");
  out.dtype = metadata(file, source, "dtype");
  const MiniLmConfig config = MiniLmConfig::from_json(metadata_json(file, source, "config"), source);
  const WordPieceSettings settings = WordPieceTokenizer::settings_from_config(
      metadata_json(file, source, "tokenizer_config"), metadata_count(file, source, "max_seq_length"),
      metadata_count(file, source, "max_input_chars_per_word"), source);
  out.tokenizer = std::make_shared<WordPieceTokenizer>(metadata(file, source, "vocab"), settings, source);
  if (out.tokenizer->vocabulary_size() != config.vocab_size)
    throw InputError(source, "__metadata__.vocab", "has " + std::to_string(out.tokenizer->vocabulary_size()) +
                                                       " pieces but config.vocab_size is " + std::to_string(config.vocab_size));
  if (settings.max_length > config.max_positions)
    throw InputError(source, "__metadata__.max_seq_length", "exceeds the model's " + std::to_string(config.max_positions) + " positions");

  out.encoder = MiniLmEncoder(config);
  torch::NoGradGuard no_grad;
  std::set<std::string> expected;
  for (auto& item : out.encoder->named_parameters()) {
    const std::string& name = item.key();
    expected.insert(name);
    const auto it = file.tensors.find(name);
    if (it == file.tensors.end()) throw InputError(source, "header." + name, "is missing");
    const torch::Tensor& stored = it->second;
    if (stored.sizes() != item.value().sizes())
      throw InputError(source, "header." + name + ".shape",
                       "is " + c10::str(stored.sizes()) + " but the model needs " + c10::str(item.value().sizes()));
    if (stored.scalar_type() != torch::kFloat32 && stored.scalar_type() != torch::kFloat16)
      throw InputError(source, "header." + name + ".dtype", "must be F32 or F16");
    item.value().copy_(stored.to(torch::kFloat32));
  }
  for (const auto& [name, tensor] : file.tensors)
    if (!expected.count(name)) throw InputError(source, "header." + name, "is not a tensor of the MiniLM encoder");
  out.encoder->eval();
  return out;
}

std::shared_ptr<MiniLmTextFeaturiser> make_minilm_featuriser(const MiniLmFile& file) {
  return std::make_shared<MiniLmTextFeaturiser>(file.encoder, file.tokenizer);
}

}  // namespace gesturegen
