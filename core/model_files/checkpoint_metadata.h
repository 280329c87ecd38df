#pragma once
// The __metadata__ strings of a gesturegen checkpoint (checkpoint.h lists them), written and
// checked without libtorch, so the checks run — and are fuzzed — before any network is built.
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "core/model/model_config.h"

namespace gesturegen {

constexpr int kCheckpointFormatVersion = 1;
constexpr const char* kCheckpointFormat = "gesturegen-checkpoint";

using CheckpointMetadata = std::map<std::string, std::string>;

// Tensors under this prefix are tables derived from the trained network for generation alone
// (inference.word_vocabulary_features: word retrieval's vocabulary featurised once, by the
// trainer). The libtorch network holds none of them: loading keeps them aside in the extras, and
// the runtime reads them where present and works without them.
constexpr const char* kInferenceTensorPrefix = "inference.";

// format, format_version, skeleton, frame and normalisation (the ted10 mean_dir_vec).
CheckpointMetadata checkpoint_identity_metadata();

// The JSON value stored as text under `key`. Throws InputError(source, "__metadata__.<key>")
// when it is missing or not JSON.
nlohmann::json checkpoint_metadata_json(const CheckpointMetadata& metadata, const std::string& source,
                                        const std::string& key);

// Checks format, version, skeleton and normalisation and returns the model config the file
// describes. Throws InputError naming the file and the field for anything else.
ModelConfig check_checkpoint_metadata(const CheckpointMetadata& metadata, const std::string& source);

}  // namespace gesturegen
