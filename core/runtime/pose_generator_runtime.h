#pragma once
// The memory-network generator's pose generator (core/model/pose_generator.h) for inference,
// in the same halves long-form generation schedules (core/generate/long_form_generation.h):
//   encode_audio    U = E_a(log-Mel), audio_feature_dims × (batch · 34)
//   unseeded_input  [V_{n1} broadcast ⊕ retrieved motion ⊕ word features ⊕ U], C' × (batch · 34)
//   seed_features   P = E_s(seed, mask), seed_feature_dims × batch
//   decode_input    the decoder (and anchor and smoothing) on [unseeded ⊕ P broadcast], 27 × (batch · T)
//   decoder_reach   the frames of a unit's end decode_input needs to give its last n frames
// Read from the model file's "generator." tensors.
#include <memory>

#include "core/model/model_config.h"
#include "core/runtime/audio_encoders.h"
#include "core/runtime/sequence_layers.h"

namespace gesturegen::runtime {

class PoseGeneratorRuntime {
 public:
  static constexpr int64_t kRetrievedDims = 28;  // aligned motion (27) + matched flag (1), or the gesture track

  // `weights` scoped to "generator."; value_dims and retrieved_dims as the torch generator's
  // (0 when the decoder reads no dictionary value or no retrieved motion).
  PoseGeneratorRuntime(const ModelWeights& weights, const GeneratorConfig& config, int64_t value_dims,
                       int64_t retrieved_dims, bool anchored);

  Sequences encode_audio(const Sequences& log_mel_db) const { return audio_encoder_->encode(log_mel_db); }
  // values: value_dims × batch (ignored without); retrieved: 28 × (batch · 34), empty reads as
  // zeros; word_features: 384 × (batch · 34), empty reads as zeros.
  Sequences unseeded_input(const Sequences& audio, const Matrix& values, const Sequences& retrieved,
                           const Sequences& word_features) const;
  // seed: 27 × (batch · seed_frames); mask: one 0/1 per sample.
  Matrix seed_features(const Sequences& seed, const Vector& mask) const;
  Sequences decode_input(const Sequences& unseeded, const Matrix& seed_features) const;
  int64_t decoder_reach(int64_t last_frames) const { return last_frames + decoder_reach_; }

  int64_t seed_frames() const { return seed_frames_; }

 private:
  int64_t seed_frames_, value_dims_, retrieved_dims_, word_feature_dims_;
  bool anchored_;
  std::unique_ptr<AudioEncoder> audio_encoder_;
  Linear seed_encoder_, word_encoder_;
  std::vector<Conv1d> decoder_;  // 3-tap layers with leaky ReLU between, then the 1-tap output
  Vector smoothing_;             // the Gaussian's taps (empty: none)
  int64_t decoder_reach_ = 0;
};

}  // namespace gesturegen::runtime
