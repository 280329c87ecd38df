#pragma once
// Speech files → a gesture Clip, the whole of `gesturegen generate` without the argument parsing
// (torch-free header, so the CLI and the Python module can include it).
//   audio (+ optional transcript)  — any file load_audio reads; without a transcript the text
//                                    side of the model sees pads only.
//   text                           — the built-in voice speaks it; the audio and its word times
//                                    come back in GeneratedClip::speech.
// The clip is in the dataset frame (up −y) at 15 fps and records its provenance (model file,
// model config, inputs, memory mode). The same inputs give the same clip.
#include <filesystem>
#include <optional>
#include <string>

#include "core/audio/audio_io.h"
#include "core/data/clip.h"

namespace gesturegen {

struct ClipRequest {
  std::filesystem::path model;                   // empty: default_model_path()
  std::optional<std::filesystem::path> audio;    // exactly one of audio / text
  std::optional<std::filesystem::path> transcript;
  std::optional<std::string> text;
  std::string device = "cpu";                    // where the network runs (compute_device.h)
};

struct GeneratedClip {
  Clip clip;
  std::optional<MonoAudio> speech;   // the voice's audio when the request was text
};

// $GESTUREGEN_MODEL when set, else <source>/assets/models/demo.safetensors.
std::filesystem::path default_model_path();

// Throws InputError for a missing/bad model, audio or transcript (naming the file).
GeneratedClip generate_clip(const ClipRequest& request);

// Writes `generated` to clip_path (atomically). Spoken text gets its WAV beside the clip
// (take.clip.json → take.wav), referenced by a relative path; audio the request read is
// referenced by its absolute path. Returns the WAV written, or an empty path.
std::filesystem::path save_generated_clip(const std::filesystem::path& clip_path, GeneratedClip& generated,
                                          const ClipRequest& request);

}  // namespace gesturegen
