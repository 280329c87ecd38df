#include "core/train/checkpoint.h"

#include "core/common/input_error.h"
#include "core/skeleton/ted10.h"
#include "core/train/safetensors.h"

namespace gesturegen {

namespace {

const char* kFormat = "gesturegen-checkpoint";
const std::string kOptimizerPrefix = "training.";

nlohmann::json normalisation_json() {
  nlohmann::json mean = nlohmann::json::array();
  for (const auto& v : ted10::mean_dir_vec()) mean.push_back({v.x(), v.y(), v.z()});
  return {{"model_sees", "dir_vec - mean_dir_vec"}, {"mean_dir_vec", mean}};
}

std::map<std::string, torch::Tensor> network_tensors(GestureNetwork& network) {
  std::map<std::string, torch::Tensor> tensors;
  for (const auto& item : network->named_parameters()) tensors[item.key()] = item.value();
  for (const auto& item : network->named_buffers()) tensors[item.key()] = item.value();
  return tensors;
}

const std::string& required(const SafetensorsFile& file, const std::string& source, const std::string& key) {
  auto it = file.metadata.find(key);
  if (it == file.metadata.end()) throw InputError(source, "__metadata__." + key, "is missing: not a gesturegen checkpoint");
  return it->second;
}

nlohmann::json parse_meta_json(const SafetensorsFile& file, const std::string& source, const std::string& key) {
  try {
    return nlohmann::json::parse(required(file, source, key));
  } catch (const nlohmann::json::parse_error& error) {
    throw InputError(source, "__metadata__." + key, std::string("is not valid JSON: ") + error.what());
  }
}

struct CheckedFile {
  SafetensorsFile file;
  ModelConfig config;
};

CheckedFile read_checked(const std::filesystem::path& path) {
  const std::string source = path.string();
  CheckedFile checked{read_safetensors(path), {}};
  const auto& file = checked.file;
  if (required(file, source, "format") != kFormat)
    throw InputError(source, "__metadata__.format", "is \"" + required(file, source, "format") + "\", not \"" + kFormat + "\"");
  const std::string& version = required(file, source, "format_version");
  if (version != std::to_string(kCheckpointFormatVersion))
    throw InputError(source, "__metadata__.format_version",
                     "is " + version + " but this build reads version " + std::to_string(kCheckpointFormatVersion) +
                         " checkpoints; retrain or convert the model");
  if (required(file, source, "skeleton") != "ted10")
    throw InputError(source, "__metadata__.skeleton", "is \"" + required(file, source, "skeleton") + "\"; only ted10 is supported");
  const nlohmann::json normalisation = parse_meta_json(file, source, "normalisation");
  const nlohmann::json expected = normalisation_json();
  bool same = normalisation.value("model_sees", "") == expected["model_sees"] &&
              normalisation.contains("mean_dir_vec") && normalisation["mean_dir_vec"].size() == ted10::kBoneCount;
  for (size_t b = 0; same && b < ted10::kBoneCount; ++b)
    for (size_t c = 0; c < 3; ++c)
      same = same && normalisation["mean_dir_vec"][b].is_array() && normalisation["mean_dir_vec"][b].size() == 3 &&
             std::abs(normalisation["mean_dir_vec"][b][c].get<double>() - expected["mean_dir_vec"][b][c].get<double>()) < 1e-6;
  if (!same) throw InputError(source, "__metadata__.normalisation", "differs from this build's ted10 mean_dir_vec");
  checked.config = parse_model_config(parse_meta_json(file, source, "model_config"), source + " (model_config)");
  return checked;
}

CheckpointExtras fill(const std::filesystem::path& path, CheckedFile& checked, GestureNetwork& network) {
  const std::string source = path.string();
  auto targets = network_tensors(network);
  for (const auto& [name, tensor] : checked.file.tensors) {
    if (name.rfind(kOptimizerPrefix, 0) == 0) continue;
    if (!targets.count(name))
      throw InputError(source, "header." + name, "is not a tensor of the " + checked.config.name + " architecture");
  }
  torch::NoGradGuard no_grad;
  for (auto& [name, target] : targets) {
    auto it = checked.file.tensors.find(name);
    if (it == checked.file.tensors.end())
      throw InputError(source, "header." + name, "is missing (the file holds another architecture or is incomplete)");
    const auto& stored = it->second;
    if (stored.scalar_type() != target.scalar_type())
      throw InputError(source, "header." + name + ".dtype", std::string("is ") + c10::toString(stored.scalar_type()) +
                                                                 ", the model needs " + c10::toString(target.scalar_type()));
    if (stored.sizes() != target.sizes())
      throw InputError(source, "header." + name + ".shape",
                       "is " + c10::str(stored.sizes()) + ", the model needs " + c10::str(target.sizes()));
    target.copy_(stored);
  }
  CheckpointExtras extras;
  extras.provenance = parse_meta_json(checked.file, source, "provenance");
  extras.training_state = parse_meta_json(checked.file, source, "training_state");
  for (const auto& [name, tensor] : checked.file.tensors)
    if (name.rfind(kOptimizerPrefix, 0) == 0) extras.training_tensors[name] = tensor;
  if (network->dictionary() && extras.training_state.contains("dictionary_rng"))
    network->dictionary()->set_rng_state(extras.training_state["dictionary_rng"].get<std::string>());
  return extras;
}

}  // namespace

void save_checkpoint(const std::filesystem::path& path, GestureNetwork& network, const CheckpointExtras& extras) {
  SafetensorsFile file;
  file.tensors = network_tensors(network);
  for (const auto& [name, tensor] : extras.training_tensors) {
    if (name.rfind(kOptimizerPrefix, 0) != 0) throw std::invalid_argument("optimizer tensor without prefix: " + name);
    file.tensors[name] = tensor;
  }
  nlohmann::json training_state = extras.training_state;
  if (network->dictionary()) training_state["dictionary_rng"] = network->dictionary()->rng_state();
  file.metadata = {{"format", kFormat},
                   {"format_version", std::to_string(kCheckpointFormatVersion)},
                   {"skeleton", "ted10"},
                   {"frame", "dataset"},
                   {"normalisation", normalisation_json().dump()},
                   {"model_config", model_config_to_json(network->config()).dump()},
                   {"parameter_counts", network->parameter_counts().dump()},
                   {"provenance", extras.provenance.dump()},
                   {"training_state", training_state.dump()}};
  write_safetensors(path, file);
}

LoadedCheckpoint load_checkpoint(const std::filesystem::path& path) {
  CheckedFile checked = read_checked(path);
  LoadedCheckpoint loaded;
  loaded.network = GestureNetwork(checked.config);
  loaded.extras = fill(path, checked, loaded.network);
  return loaded;
}

CheckpointExtras load_checkpoint_into(const std::filesystem::path& path, GestureNetwork& network) {
  CheckedFile checked = read_checked(path);
  if (checked.config.text_features != network->config().text_features)
    throw InputError(path.string(), "__metadata__.model_config.text_features",
                     "the file was trained with the \"" + to_string(checked.config.text_features) +
                         "\" text featuriser but the model being loaded uses \"" +
                         to_string(network->config().text_features) + "\"; one cannot run with the other's features");
  if (architecture_json(checked.config) != architecture_json(network->config()))
    throw InputError(path.string(), "__metadata__.model_config",
                     "describes another architecture (" + checked.config.name + ") than the model being loaded (" +
                         network->config().name + ")");
  return fill(path, checked, network);
}

}  // namespace gesturegen
