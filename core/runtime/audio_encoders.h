#pragma once
// The generator's audio encoders (core/model/audio_encoder.h) for inference: a segment's 70
// log-Mel frames → one feature per pose frame. UNet (paper Fig. 3), AST (one patch token per pose
// frame through a transformer) and Mixed (the UNet with a transformer at its bottleneck), read
// from the model file under the torch modules' names ("generator.audio_encoder.…").
#include <memory>

#include "core/model/model_config.h"
#include "core/runtime/sequence_layers.h"

namespace gesturegen::runtime {

// The networks' input scale of a log-Mel (core/model/audio_encoder.h scale_log_mel): dB / 40 + 1.
Sequences scaled_log_mel(const Sequences& log_mel_db);

class AudioEncoder {
 public:
  virtual ~AudioEncoder() = default;
  // 128 mels × (batch · 70), dB → audio_feature_dims × (batch · 34).
  virtual Sequences encode(const Sequences& log_mel_db) const = 0;
};

// `weights` scoped to the encoder ("generator.audio_encoder."). Throws InputError naming the file
// and tensor for weights that do not fit `config`.
std::unique_ptr<AudioEncoder> read_audio_encoder(const ModelWeights& weights, const GeneratorConfig& config);

}  // namespace gesturegen::runtime
