#include "core/generate/long_form_generation.h"

#include <cmath>
#include <cstring>

#include "core/audio/audio_io.h"
#include "core/audio/log_mel.h"
#include "core/common/input_error.h"
#include "core/data/dataset.h"
#include "core/skeleton/normalisation.h"
#include "core/text/frame_alignment.h"
#include "core/text/word_token.h"
#include "core/train/frame_word_features.h"
#include "core/train/text_featuriser_choice.h"

namespace gesturegen {

int generated_frame_count(size_t sample_count) {
  const double seconds = double(sample_count) / kModelSampleRate;
  return std::max(1, int(std::ceil(seconds * 15.0 - 1e-9)));
}

namespace {
int unit_count(int frames) {
  // Enough units that the last one reaches the final frame.
  if (frames <= kSegmentFrames) return 1;
  return 1 + int(std::ceil(double(frames - kSegmentFrames) / kGenerationStride));
}
}  // namespace

PoseSequence blend_units(const std::vector<PoseSequence>& units, int frames) {
  PoseSequence out = PoseSequence::Zero(frames, ted10::kPoseDims);
  for (size_t u = 0; u < units.size(); ++u) {
    const int start = int(u) * kGenerationStride;
    for (int f = 0; f < kSegmentFrames && start + f < frames; ++f) {
      if (u > 0 && f < kCrossFadeFrames) {
        const float w = float(f + 1) / float(kCrossFadeFrames + 1);
        out.row(start + f) = (1.f - w) * out.row(start + f) + w * units[u].row(f);
      } else {
        out.row(start + f) = units[u].row(f);
      }
    }
  }
  return out;
}

const TextFeaturiser& text_featuriser_for(const GestureNetwork& network) {
  const ModelConfig& config = network->config();
  // The featurisers are shared and kept for the whole process (text_featuriser_choice.h).
  return *text_featuriser_for(reads_text_features(config) ? config.text_features : TextFeatures::Hashed,
                              "model " + config.name);
}

PoseSequence generate_gestures(GestureNetwork& network, const GenerationInput& input, const TextFeaturiser& featuriser) {
  if (input.samples.empty()) throw InputError("audio", "", "is empty: there is no speech to gesture to");
  const int frames = generated_frame_count(input.samples.size());
  const int units = unit_count(frames);
  // Pad the audio with silence to cover the last unit's window, so every unit's mel slice is
  // real spectrogram (the dataset builder pads past a clip's end by mirroring; silence is the
  // honest answer for speech that has ended).
  const int covered_frames = (units - 1) * kGenerationStride + kSegmentFrames;
  std::vector<float> samples = input.samples;
  samples.resize(std::max(samples.size(), size_t(std::ceil(covered_frames / 15.0 * kModelSampleRate))), 0.f);
  const LogMelSpectrogram clip_mel = log_mel(samples);
  const std::vector<std::string> words = words_per_frame(input.words, covered_frames);

  // Every unit's text feature in one batch: they do not depend on the seeds chained below.
  const ModelConfig& config = network->config();
  std::vector<std::vector<std::string>> unit_words(static_cast<size_t>(units));
  for (int u = 0; u < units; ++u)
    unit_words[size_t(u)].assign(words.begin() + u * kGenerationStride, words.begin() + u * kGenerationStride + kSegmentFrames);
  std::vector<TextFeature> text_features(static_cast<size_t>(units), TextFeature{});
  if (reads_text_features(config)) {
    if (to_string(config.text_features) != featuriser.name())
      throw InputError("model", "text_features",
                       "was trained with the \"" + to_string(config.text_features) + "\" text featuriser; it cannot run with \"" +
                           featuriser.name() + "\" features");
    text_features = featuriser.featurise_all(unit_words);
  }

  torch::NoGradGuard no_grad;
  network->eval();
  const int64_t seed_frames = config.generator.seed_frames;
  std::vector<PoseSequence> outputs;
  torch::Tensor previous;
  for (int u = 0; u < units; ++u) {
    const int first = u * kGenerationStride;
    const LogMelSpectrogram mel = log_mel_frames_for_segment(clip_mel, first, covered_frames, kSegmentFrames, 15.0);
    SegmentInputs in;
    in.log_mel = torch::from_blob(const_cast<float*>(mel.values.data()), {1, kMels, kSegmentMelFrames}).clone();
    const std::vector<std::string>& frame_words = unit_words[size_t(u)];
    in.text_feature = torch::from_blob(text_features[size_t(u)].data(), {1, kTextFeatureDims}).clone();
    in.word_tokens = torch::empty({1, kSegmentFrames}, torch::kInt64);
    for (int f = 0; f < kSegmentFrames; ++f) in.word_tokens[0][f] = word_token(frame_words[size_t(f)]);
    if (config.generator.word_feature_dims > 0) in.word_features = frame_word_features(featuriser, {frame_words});
    // The same window of raw speech the dataset builder stores with a segment.
    const size_t audio_start = size_t(std::llround(first * double(kModelSampleRate) / 15.0));
    in.audio = torch::from_blob(samples.data() + audio_start, {1, int64_t(kSegmentAudioSamples)}).clone();
    in.speaker = torch::full({1}, int64_t(-1), torch::kInt64);
    in.seed = torch::zeros({1, seed_frames, ted10::kPoseDims});
    in.seed_mask = torch::zeros({1});
    if (previous.defined()) {
      in.seed = previous.narrow(1, kSegmentFrames - seed_frames, seed_frames);
      in.seed_mask = torch::ones({1});
    }
    previous = network->generate(in).poses.contiguous();
    PoseSequence unit(kSegmentFrames, ted10::kPoseDims);
    std::memcpy(unit.data(), previous.data_ptr<float>(), sizeof(float) * unit.size());
    outputs.push_back(unit);
  }
  return add_mean_pose(blend_units(outputs, frames));
}

}  // namespace gesturegen

// ---- files → clip (clip_generation.h) -------------------------------------------------------

#include <cstdlib>

#include "core/audio/voice.h"
#include "core/generate/clip_generation.h"
#include "core/text/transcript_io.h"
#include "core/train/checkpoint.h"
#include "core/train/text_featuriser_choice.h"

namespace gesturegen {

std::filesystem::path default_model_path() {
  if (const char* env = std::getenv("GESTUREGEN_MODEL"); env && *env) return env;
  return std::filesystem::path(GESTUREGEN_SOURCE_DIR) / "assets" / "models" / "demo.safetensors";
}

GeneratedClip generate_clip(const ClipRequest& request) {
  if (request.audio.has_value() == request.text.has_value())
    throw InputError("arguments", "--audio/--text", "give exactly one of an audio file or a text to speak");
  const std::filesystem::path model_path = request.model.empty() ? default_model_path() : request.model;
  if (!std::filesystem::exists(model_path))
    throw InputError(model_path.string(), "", "model file does not exist (pass --model or train one with gesturegen train)");
  GeneratedClip result;
  GenerationInput input;
  nlohmann::json inputs = nlohmann::json::object();
  if (request.audio) {
    MonoAudio audio = load_audio(*request.audio);
    input.samples = std::move(audio.samples);
    inputs["audio"] = request.audio->string();
    if (request.transcript) {
      TranscriptFile transcript = read_transcript(*request.transcript);
      if (transcript.has_times()) {
        check_transcript_within(transcript.words, double(input.samples.size()) / kModelSampleRate,
                                request.transcript->string());
        input.words = transcript.words;
      }
      // A plain-text transcript has no times to align with the audio: the text side sees pads.
      inputs["transcript"] = request.transcript->string();
      inputs["transcript_timed"] = transcript.has_times();
    }
  } else {
    SpokenText spoken = speak(*request.text);
    input.samples = spoken.audio.samples;
    input.words = spoken.transcript;
    inputs["text"] = *request.text;
    result.speech = spoken.audio;
  }
  LoadedCheckpoint loaded = load_checkpoint(model_path);
  const ModelConfig& model_config = loaded.network->config();
  // A model that reads no text feature needs no featuriser's weights.
  const auto featuriser = text_featuriser_for(
      reads_text_features(model_config) ? model_config.text_features : TextFeatures::Hashed, model_path.string());
  Clip& clip = result.clip;
  clip.fps = 15.0;
  clip.frame = CoordinateFrame::Dataset;
  clip.dir_vecs = generate_gestures(loaded.network, input, *featuriser);
  if (!input.words.empty()) clip.transcript = input.words;
  const ModelConfig& config = loaded.network->config();
  clip.provenance = {{"model", model_path.string()},
                     {"config", config.name},
                     {"family", to_string(config.family)},
                     {"text_features", to_string(config.text_features)},
                     {"memory_mode", !config.dictionary.enabled ? "none"
                                     : config.dictionary.delta == 0 ? "static" : "dynamic"},
                     {"seed", config.training.seed},
                     {"inputs", inputs},
                     {"generator", "gesturegen " GESTUREGEN_VERSION}};
  if (config.family == ModelFamily::MemoryGan) clip.provenance["backbone"] = to_string(config.generator.backbone);
  return result;
}

std::filesystem::path save_generated_clip(const std::filesystem::path& clip_path, GeneratedClip& generated,
                                          const ClipRequest& request) {
  std::filesystem::path wav;
  if (generated.speech) {
    wav = file_beside_clip(clip_path, ".wav");
    write_wav(wav, *generated.speech);
    generated.clip.audio = AudioReference{wav.filename().string(), 0.0};
  } else if (request.audio) {
    generated.clip.audio = AudioReference{std::filesystem::absolute(*request.audio).string(), 0.0};
  }
  write_clip(clip_path, generated.clip);
  return wav;
}

}  // namespace gesturegen
