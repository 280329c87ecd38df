#include "core/generate/clip_generation.h"

#include <cstdlib>
#include <future>
#include <mutex>

#include "core/audio/audio_io.h"
#include "core/common/input_error.h"
#include "core/gesture_dictionary/dictionary_compositing.h"
#include "core/gesture_dictionary/dictionary_playback.h"
#include "core/gesture_dictionary/phrase_matching.h"
#include "core/model_files/checkpoint_metadata.h"
#include "core/model_inputs/text_featuriser_choice.h"
#include "core/runtime/generation_units.h"
#include "core/runtime/runtime_long_form.h"

namespace gesturegen {

namespace {

// Generation runs on the torch-free runtime, on the CPU: "cpu" is the one device it takes.
void check_generation_device(const std::string& device) {
  if (device != "cpu")
    throw InputError("--device", "",
                     "is '" + device + "'; generation runs on the CPU (gesturegen's torch-free runtime), so cpu is the "
                     "one choice here (train, evaluate and bench take cuda)");
}

}  // namespace

class GenerationModel {
 public:
  GenerationModel(std::filesystem::path path, const std::string& device) : path_(std::move(path)) {
    check_generation_device(device);
    const ModelWeights weights = ModelWeights::read(path_);
    const ModelConfig config = check_checkpoint_metadata(weights.metadata(), path_.string());
    // The text featuriser is opened on a second thread while the networks are read: the two are
    // independent, and opening MiniLM (its header and tokenizer) is as long as reading the
    // networks, together most of a short clip's time. A model that reads no text feature needs no
    // featuriser's weights. A bad model file is reported first, as when the two ran in turn
    // (the future waits for its thread however this returns).
    std::future<std::shared_ptr<const TextFeaturiser>> featuriser = std::async(std::launch::async, [this, &config] {
      return text_featuriser_for(reads_text_features(config) ? config.text_features : TextFeatures::Hashed, path_.string());
    });
    model_ = std::make_shared<const runtime::RuntimeModel>(weights, config);
    featuriser_ = featuriser.get();
  }

  Clip generate(const Speech& speech, const GenerationSettings& settings) {
    const GestureMemoryEntries* gesture_memory = model_->gesture_memory();
    if (!(settings.memory_strength >= 0.f && settings.memory_strength <= 1.f))
      throw InputError("arguments", "memory_strength", "is " + std::to_string(settings.memory_strength) + "; it must be from 0 to 1");
    if (!gesture_memory && settings.memory_strength != 1.f)
      throw InputError("arguments", "memory_strength",
                       "is given, but model " + path_.string() + " (config " + model_->config().name +
                           ") has no gesture memory to follow");
    const std::vector<float>& samples = speech.audio.samples;
    const Transcript& words = speech.words;
    Clip clip;
    nlohmann::json followed;
    std::optional<DictionaryPlan> dictionary;
    runtime::GestureMemoryInput memory;
    memory.strength = settings.memory_strength;
    {
      const std::lock_guard<std::mutex> one_at_a_time(mutex_);
      if (settings.dictionary)
        dictionary = plan_dictionary(*settings.dictionary, words, generated_frame_count(samples.size()),
                                     similar_phrase_featuriser());
      if (gesture_memory) {
        // Retrieved once: the track follows these entries and the provenance names them.
        std::vector<SpokenGesture> gestures = gesture_memory->retrieve(spoken_words_of(samples.size(), words), *featuriser_);
        // The user's entries win: a word spoken where one plays follows no learned gesture.
        if (dictionary)
          for (SpokenGesture& g : gestures)
            for (const PlayedEntry& p : dictionary->schedule.played)
              if (g.word.onset >= p.start && g.word.onset < p.end) g.entries.clear();
        memory.entries.emplace();
        for (const SpokenGesture& g : gestures) {
          auto& list = memory.entries->emplace_back();
          for (const RetrievedEntry& e : g.entries) list.push_back(e.entry);
        }
        followed = gesture_memory->followed_json(gestures);
      }
      clip.dir_vecs = runtime::generate_gestures(*model_, samples, words, *featuriser_, memory);
    }
    if (dictionary) play_entries(clip.dir_vecs, *settings.dictionary, dictionary->schedule);
    clip.fps = 15.0;
    clip.frame = CoordinateFrame::Dataset;
    if (!speech.words.empty()) clip.transcript = speech.words;
    clip.provenance = provenance(speech);
    if (gesture_memory)
      clip.provenance["gesture_memory"] = {{"strength", memory.strength}, {"followed", std::move(followed)}};
    if (dictionary) clip.provenance["gesture_dictionary"] = dictionary_report_json(*settings.dictionary, *dictionary);
    return clip;
  }

 private:
  // MiniLM for the dictionary's similar phrases whatever the model reads (a hashed featuriser
  // knows no synonyms; text_featuriser_for keeps it for the process); null without its weights,
  // and the dictionary then plays said phrases only. Under mutex_.
  const TextFeaturiser* similar_phrase_featuriser() {
    if (!phrase_featuriser_ && find_minilm_weights())
      phrase_featuriser_ = text_featuriser_for(TextFeatures::MiniLM, "the gesture dictionary's similar phrases");
    return phrase_featuriser_.get();
  }

  nlohmann::json provenance(const Speech& speech) const {
    const ModelConfig& config = model_->config();
    nlohmann::json provenance = {{"model", path_.string()},
                                 {"config", config.name},
                                 {"family", to_string(config.family)},
                                 {"text_features", to_string(config.text_features)},
                                 {"memory_mode", config.gesture_memory.enabled ? "gesture"
                                                 : !config.dictionary.enabled  ? "none"
                                                 : config.dictionary.delta == 0 ? "static" : "dynamic"},
                                 {"seed", config.training.seed},
                                 {"inputs", speech.inputs},
                                 {"generator", "gesturegen " GESTUREGEN_VERSION}};
    if (config.family == ModelFamily::MemoryGan) provenance["backbone"] = to_string(config.generator.backbone);
    return provenance;
  }

  std::filesystem::path path_;
  std::shared_ptr<const runtime::RuntimeModel> model_;
  std::shared_ptr<const TextFeaturiser> featuriser_;
  std::shared_ptr<const TextFeaturiser> phrase_featuriser_;
  std::mutex mutex_;  // calls take turns (the featurisers' caches, the dictionary's phrase features)
};

std::filesystem::path default_model_path() {
  if (const char* env = std::getenv("GESTUREGEN_MODEL"); env && *env) return env;
  return std::filesystem::path(GESTUREGEN_SOURCE_DIR) / "assets" / "models" / "demo.safetensors";
}

std::shared_ptr<GenerationModel> open_generation_model(const std::filesystem::path& model, const std::string& device) {
  const std::filesystem::path path = model.empty() ? default_model_path() : model;
  if (!std::filesystem::exists(path))
    throw InputError(path.string(), "", "model file does not exist (pass --model or train one with gesturegen train)");
  return std::make_shared<GenerationModel>(path, device);
}

Clip generate_clip(GenerationModel& model, const Speech& speech, const GenerationSettings& settings) {
  return model.generate(speech, settings);
}

std::filesystem::path save_generated_clip(const std::filesystem::path& clip_path, Clip& clip, const Speech& speech) {
  std::filesystem::path wav;
  if (speech.audio_file) {
    clip.audio = AudioReference{std::filesystem::absolute(*speech.audio_file).string(), 0.0};
  } else {
    wav = file_beside_clip(clip_path, ".wav");
    write_wav(wav, speech.audio);
    clip.audio = AudioReference{wav.filename().string(), 0.0};
  }
  write_clip(clip_path, clip);
  return wav;
}

}  // namespace gesturegen
