#include "core/runtime/pose_autoencoder_decoder.h"

#include "core/data/dataset.h"
#include "core/skeleton/ted10.h"

namespace gesturegen::runtime {

namespace {
constexpr int64_t kHalfFrames = kSegmentFrames / 2;  // the code's 17 frames, before the stride-2 transpose
constexpr int64_t kCodeChannels = 32;
constexpr float kLeakySlope = 0.2f;
}  // namespace

PoseAutoencoderDecoder::PoseAutoencoderDecoder(const ModelWeights& w, const PoseAutoencoderConfig& config) {
  // The torch Sequential indices (pose_autoencoder.cpp): Linear 0, BN 1, leaky 2, Linear 3, and
  // conv 0, BN 1, leaky 2, transpose 3, BN 4, leaky 5, conv 6, BN 7, leaky 8, conv 9.
  fc_in_ = Linear::read(w, "decoder_fc.0", config.latent_dims, config.hidden);
  fc_norm_ = BatchNorm::read(w, "decoder_fc.1", config.hidden);
  fc_out_ = Linear::read(w, "decoder_fc.3", config.hidden, kCodeChannels * kHalfFrames);
  conv0_ = Conv1d::read(w, "decoder_conv.0", kCodeChannels, 64, 3, 1, 1);
  norm0_ = BatchNorm::read(w, "decoder_conv.1", 64);
  upsample_ = ConvTranspose1d::read(w, "decoder_conv.3", 64, 64, 4, 2, 1);
  norm1_ = BatchNorm::read(w, "decoder_conv.4", 64);
  conv2_ = Conv1d::read(w, "decoder_conv.6", 64, 32, 3, 1, 1);
  norm2_ = BatchNorm::read(w, "decoder_conv.7", 32);
  conv3_ = Conv1d::read(w, "decoder_conv.9", 32, ted10::kPoseDims, 3, 1, 1);
}

Sequences PoseAutoencoderDecoder::decode(const Matrix& latents) const {
  const int64_t batch = latents.cols();
  Matrix hidden = fc_in_(latents);
  fc_norm_.apply(hidden);
  leaky_relu(hidden, kLeakySlope);
  const Matrix code = fc_out_(hidden);  // (32 · 17) × batch, channel-major as torch's view reads it
  Sequences x{Matrix(kCodeChannels, batch * kHalfFrames), batch, kHalfFrames};
  for (int64_t b = 0; b < batch; ++b)
    x.values.middleCols(b * kHalfFrames, kHalfFrames) =
        Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(code.col(b).data(),
                                                                                              kCodeChannels, kHalfFrames);
  auto step = [](Sequences y, const BatchNorm& norm) {
    norm.apply(y.values);
    leaky_relu(y.values, kLeakySlope);
    return y;
  };
  x = step(conv0_(x), norm0_);
  x = step(upsample_(x), norm1_);
  x = step(conv2_(x), norm2_);
  return conv3_(x);
}

}  // namespace gesturegen::runtime
