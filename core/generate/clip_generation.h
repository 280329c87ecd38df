#pragma once
// Speech → a gesture Clip, the whole of `gesturegen generate` without the argument parsing
// (torch-free header, so the CLI and the Python module can include it). The speech arrives as
// a value (core/speech/speech.h), read once by the front end; the model is opened first, so a
// bad model file is reported before any speech is decoded, transcribed or spoken.
// The clip is in the dataset frame (up −y) at 15 fps and records its provenance (model file,
// model config, inputs, memory mode). The same inputs give the same clip.
#include <filesystem>
#include <memory>
#include <string>

#include "core/data/clip.h"
#include "core/gesture_dictionary/gesture_dictionary.h"
#include "core/speech/speech.h"

namespace gesturegen {

// A model file opened for generation: its network on its device and the text featuriser it
// reads. Opaque outside the networks library; one may generate from several threads (calls
// take turns).
class GenerationModel;

// $GESTUREGEN_MODEL when set, else <source>/assets/models/demo.safetensors.
std::filesystem::path default_model_path();

// `model` empty: default_model_path(). `device`: where the network runs (compute_device.h).
// Throws InputError naming the file for a missing or bad model file, and for a MiniLM model
// whose MiniLM weights cannot be found.
std::shared_ptr<GenerationModel> open_generation_model(const std::filesystem::path& model, const std::string& device);

// How a clip is generated beyond its speech.
struct GenerationSettings {
  // A gesture-memory model (docs/model.md "The gesture memory"): how strongly the retrieved
  // gestures are followed, 0 (audio only) to 1 (as trained). Another model refuses any value but 1.
  float memory_strength = 1.f;
  // The user's gesture dictionary (docs/dictionary.md): its entries play where their phrases are
  // spoken, over the generated motion, and win over a gesture memory's own retrievals there. The
  // clip's provenance "gesture_dictionary" says what played and what did not. Null: none.
  std::shared_ptr<const GestureDictionary> dictionary;
};

// Throws InputError("audio", …) for empty audio, and InputError("arguments", "memory_strength", …)
// for a strength outside [0, 1] or other than 1 for a model without a gesture memory.
Clip generate_clip(GenerationModel& model, const Speech& speech, const GenerationSettings& settings = {});

// Writes `clip` to clip_path (atomically) with its speech: audio read from a file is referenced
// by its absolute path; audio that exists only in memory (the voice's, an array's) is written as
// a WAV beside the clip (take.clip.json → take.wav) and referenced by a relative path. Returns
// the WAV written, or an empty path.
std::filesystem::path save_generated_clip(const std::filesystem::path& clip_path, Clip& clip, const Speech& speech);

}  // namespace gesturegen
