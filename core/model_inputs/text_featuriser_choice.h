#pragma once
// Which text featuriser a model reads, and where the MiniLM weights are (docs/text_features.md).
// Torch-free header: the CLI and the Python module include it.
//
// The weights are looked for, in this order:
//   1. $GESTUREGEN_MINILM: a text-encoder .safetensors file, or a folder holding one; when set,
//      it is the only place looked in (set it to a place without weights to run without them);
//   2. each folder given to add_minilm_search_folder (the Python module adds the assets/models/
//      minilm folder beside itself, where the Blender add-on's zip carries them);
//   3. <source tree>/tools/models/minilm, where scripts/setup.sh converts them.
// In a folder, minilm.safetensors (float32) is taken before minilm-f16.safetensors.
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/data/dataset.h"
#include "core/model/model_config.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

void add_minilm_search_folder(const std::filesystem::path& folder);
std::vector<std::filesystem::path> minilm_search_places();    // in the order above, for messages
std::optional<std::filesystem::path> find_minilm_weights();   // the first file found

// The featuriser for `features`, shared and kept for the whole process. The hashed one always
// exists; MiniLM is loaded from find_minilm_weights() once per process and file. Without weights, InputError:
//   "<who>: text_features: was trained with the "minilm" text featuriser, but no MiniLM weights
//    were found (looked in …); it cannot run with the "hashed" featuriser: run scripts/setup.sh …"
std::shared_ptr<const TextFeaturiser> text_featuriser_for(TextFeatures features, const std::string& who);

// For training with a config that asks for `wanted`: MiniLM when its weights are there; without
// them Hashed, said once per process to `log` (stderr when null), so a run still starts on a
// machine that could not download the weights — and records what it really used.
TextFeatures available_text_features(TextFeatures wanted, std::ostream* log);

// The dataset as a model of `config` reads it: `data` itself when the model reads no text
// feature (reads_text_features) or the dataset stores its featuriser's features already; else a
// TextFeaturedDataset (core/data/text_featured_dataset.h) made in `holder`. `who` names the
// model in the error text_featuriser_for throws without weights.
const Dataset& dataset_for_model(const Dataset& data, const ModelConfig& config, const std::string& who,
                                 std::unique_ptr<Dataset>& holder, std::ostream* progress);

}  // namespace gesturegen
