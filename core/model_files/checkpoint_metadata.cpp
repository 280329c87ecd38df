#include "core/model_files/checkpoint_metadata.h"

#include <cmath>

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_file.h"
#include "core/skeleton/ted10.h"

namespace gesturegen {

namespace {

nlohmann::json normalisation_json() {
  nlohmann::json mean = nlohmann::json::array();
  for (const auto& v : ted10::mean_dir_vec()) mean.push_back({v.x(), v.y(), v.z()});
  return {{"model_sees", "dir_vec - mean_dir_vec"}, {"mean_dir_vec", mean}};
}

const std::string& required(const CheckpointMetadata& metadata, const std::string& source, const std::string& key) {
  auto it = metadata.find(key);
  if (it == metadata.end()) throw InputError(source, "__metadata__." + key, "is missing: not a gesturegen checkpoint");
  return it->second;
}

// The stored normalisation is this build's: the same model_sees text and mean_dir_vec to 1e-6.
bool same_normalisation(const nlohmann::json& stored) {
  const nlohmann::json expected = normalisation_json();
  if (!stored.is_object() || stored.value("model_sees", nlohmann::json()) != expected["model_sees"]) return false;
  const auto mean = stored.find("mean_dir_vec");
  if (mean == stored.end() || !mean->is_array() || mean->size() != ted10::kBoneCount) return false;
  for (size_t b = 0; b < ted10::kBoneCount; ++b) {
    const nlohmann::json& vector = (*mean)[b];
    if (!vector.is_array() || vector.size() != 3) return false;
    for (size_t c = 0; c < 3; ++c)
      if (!vector[c].is_number() ||
          !(std::abs(vector[c].get<double>() - expected["mean_dir_vec"][b][c].get<double>()) < 1e-6))
        return false;
  }
  return true;
}

}  // namespace

CheckpointMetadata checkpoint_identity_metadata() {
  return {{"format", kCheckpointFormat},
          {"format_version", std::to_string(kCheckpointFormatVersion)},
          {"skeleton", "ted10"},
          {"frame", "dataset"},
          {"normalisation", normalisation_json().dump()}};
}

nlohmann::json checkpoint_metadata_json(const CheckpointMetadata& metadata, const std::string& source,
                                        const std::string& key) {
  const std::string& text = required(metadata, source, key);
  return parse_json_text(text, source, "__metadata__." + key);
}

ModelConfig check_checkpoint_metadata(const CheckpointMetadata& metadata, const std::string& source) {
  check_format(JsonFields(nlohmann::json(metadata), source, "__metadata__"), kCheckpointFormat, kCheckpointFormatVersion,
               {"format_version"});
  const std::string& skeleton = required(metadata, source, "skeleton");
  if (skeleton != "ted10")
    throw InputError(source, "__metadata__.skeleton", "is \"" + skeleton + "\"; only ted10 is supported");
  if (!same_normalisation(checkpoint_metadata_json(metadata, source, "normalisation")))
    throw InputError(source, "__metadata__.normalisation", "differs from this build's ted10 mean_dir_vec");
  return parse_model_config(checkpoint_metadata_json(metadata, source, "model_config"), source + " (model_config)");
}

}  // namespace gesturegen
