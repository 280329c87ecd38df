#pragma once
// The pose autoencoder's decoder (core/model/pose_autoencoder.h) for inference: a latent (the
// dictionary's value space) → 34 frames of mean-subtracted dir-vecs. Generation needs it for a
// dictionary whose retrieved value's motion the decoder reads (generator.retrieved_motion).
#include "core/model/model_config.h"
#include "core/runtime/sequence_layers.h"

namespace gesturegen::runtime {

class PoseAutoencoderDecoder {
 public:
  // `weights` scoped to "pose_autoencoder.".
  PoseAutoencoderDecoder(const ModelWeights& weights, const PoseAutoencoderConfig& config);
  // latent_dims × batch → 27 × (batch · 34).
  Sequences decode(const Matrix& latents) const;

 private:
  Linear fc_in_, fc_out_;
  BatchNorm fc_norm_;
  Conv1d conv0_, conv2_, conv3_;
  ConvTranspose1d upsample_;
  BatchNorm norm0_, norm1_, norm2_;
};

}  // namespace gesturegen::runtime
