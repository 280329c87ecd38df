#include "core/model_files/checkpoint.h"

#include "core/common/input_error.h"
#include "core/model_files/checkpoint_metadata.h"
#include "core/model_files/safetensors.h"

namespace gesturegen {

namespace {

const std::string kOptimizerPrefix = "training.";

bool is_inference_table(const std::string& name) { return name.rfind(kInferenceTensorPrefix, 0) == 0; }

struct CheckedFile {
  SafetensorsFile file;
  ModelConfig config;
};

CheckedFile read_checked(const std::filesystem::path& path) {
  CheckedFile checked{read_safetensors(path), {}};
  checked.config = check_checkpoint_metadata(checked.file.metadata, path.string());
  // The dictionary is the one part of a network whose size a config can make enormous (up to
  // 10^8 slots): its keys must be in the file, of the config's shape, before a network that size
  // is built, so a crafted config cannot make the load allocate what the file does not hold.
  const DictionaryConfig& dictionary = checked.config.dictionary;
  if (checked.config.family == ModelFamily::MemoryGan && dictionary.enabled) {
    const auto keys = checked.file.tensors.find("dictionary.keys");
    const std::vector<int64_t> expected = {dictionary.memory_size, dictionary.key_dims};
    if (keys == checked.file.tensors.end() || keys->second.sizes().vec() != expected)
      throw InputError(path.string(), "header.dictionary.keys",
                       "is missing or not of the shape [" + std::to_string(dictionary.memory_size) + ", " +
                           std::to_string(dictionary.key_dims) + "] the model config's dictionary needs");
  }
  return checked;
}

CheckpointExtras fill(const std::filesystem::path& path, CheckedFile& checked, GestureNetwork& network) {
  const std::string source = path.string();
  auto targets = network_tensors(network);
  for (const auto& [name, tensor] : checked.file.tensors) {
    if (name.rfind(kOptimizerPrefix, 0) == 0 || is_inference_table(name)) continue;
    if (!targets.count(name))
      throw InputError(source, "header." + name, "is not a tensor of the " + checked.config.name + " architecture");
  }
  torch::NoGradGuard no_grad;
  for (auto& [name, target] : targets) {
    auto it = checked.file.tensors.find(name);
    if (it == checked.file.tensors.end() &&
        (name == "dictionary.slot_segment" || name == "dictionary.slot_clip" || name == "dictionary.slot_words")) {
      // A model file from before slots recorded their writer: every slot was written, by an
      // unknown segment and clip with unknown words, so every slot may answer a read, as it did.
      target.fill_(name == "dictionary.slot_clip" ? kUnknownWriter : name == "dictionary.slot_words" ? 0 : int64_t(-1));
      continue;
    }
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
  extras.provenance = checkpoint_metadata_json(checked.file.metadata, source, "provenance");
  extras.training_state = checkpoint_metadata_json(checked.file.metadata, source, "training_state");
  for (const auto& [name, tensor] : checked.file.tensors)
    if (name.rfind(kOptimizerPrefix, 0) == 0) extras.training_tensors[name] = tensor;
    else if (is_inference_table(name)) extras.inference_tensors[name] = tensor;
  if (network->dictionary() && extras.training_state.is_object() && extras.training_state.contains("dictionary_rng")) {
    const nlohmann::json& rng = extras.training_state["dictionary_rng"];
    if (!rng.is_string()) throw InputError(source, "__metadata__.training_state.dictionary_rng", "must be a string");
    network->dictionary()->set_rng_state(rng.get<std::string>());
  }
  return extras;
}

}  // namespace

std::map<std::string, torch::Tensor> network_tensors(GestureNetwork& network) {
  std::map<std::string, torch::Tensor> tensors;
  for (const auto& item : network->named_parameters()) tensors[item.key()] = item.value();
  for (const auto& item : network->named_buffers()) tensors[item.key()] = item.value();
  return tensors;
}

void save_checkpoint(const std::filesystem::path& path, GestureNetwork& network, const CheckpointExtras& extras) {
  SafetensorsFile file;
  file.tensors = network_tensors(network);
  for (const auto& [name, tensor] : extras.training_tensors) {
    if (name.rfind(kOptimizerPrefix, 0) != 0) throw std::invalid_argument("optimizer tensor without prefix: " + name);
    file.tensors[name] = tensor;
  }
  for (const auto& [name, tensor] : extras.inference_tensors) {
    if (!is_inference_table(name)) throw std::invalid_argument("inference table without prefix: " + name);
    file.tensors[name] = tensor;
  }
  nlohmann::json training_state = extras.training_state;
  if (network->dictionary()) training_state["dictionary_rng"] = network->dictionary()->rng_state();
  file.metadata = checkpoint_identity_metadata();
  file.metadata["model_config"] = model_config_to_json(network->config()).dump();
  file.metadata["parameter_counts"] = network->parameter_counts().dump();
  file.metadata["provenance"] = extras.provenance.dump();
  file.metadata["training_state"] = training_state.dump();
  write_safetensors(path, file);
}

LoadedCheckpoint load_checkpoint(const std::filesystem::path& path, torch::Device device) {
  CheckedFile checked = read_checked(path);
  LoadedCheckpoint loaded;
  loaded.network = GestureNetwork(checked.config);
  loaded.extras = fill(path, checked, loaded.network);
  loaded.network->to(device);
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
