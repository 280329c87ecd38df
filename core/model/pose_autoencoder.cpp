#include "core/model/pose_autoencoder.h"

#include "core/data/dataset.h"
#include "core/skeleton/ted10.h"
#include "core/model/synced_batch_norm.h"

namespace gesturegen {

namespace nn = torch::nn;

namespace {
constexpr int64_t kHalfFrames = kSegmentFrames / 2;  // 17 after the one stride-2 conv
constexpr int64_t kCodeChannels = 32;

nn::LeakyReLU leaky() { return nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2)); }
nn::Conv1d conv(int64_t in, int64_t out, int64_t kernel, int64_t stride = 1) {
  return nn::Conv1d(nn::Conv1dOptions(in, out, kernel).stride(stride).padding(kernel == 4 ? 1 : kernel / 2));
}
}  // namespace

PoseAutoencoderImpl::PoseAutoencoderImpl(const PoseAutoencoderConfig& config) {
  // 27 → 32 → 64 → 64 → 32 channels over time; the stride-2 conv halves 34 frames to 17.
  encoder_conv_ = register_module("encoder_conv", nn::Sequential(
      conv(ted10::kPoseDims, 32, 3), SyncedBatchNorm1d(32), leaky(),
      conv(32, 64, 4, 2), SyncedBatchNorm1d(64), leaky(),
      conv(64, 64, 3), SyncedBatchNorm1d(64), leaky(),
      conv(64, kCodeChannels, 3)));
  encoder_fc_ = register_module("encoder_fc", nn::Sequential(
      nn::Linear(kCodeChannels * kHalfFrames, config.hidden), SyncedBatchNorm1d(config.hidden), leaky(),
      nn::Linear(config.hidden, config.latent_dims)));
  decoder_fc_ = register_module("decoder_fc", nn::Sequential(
      nn::Linear(config.latent_dims, config.hidden), SyncedBatchNorm1d(config.hidden), leaky(),
      nn::Linear(config.hidden, kCodeChannels * kHalfFrames)));
  decoder_conv_ = register_module("decoder_conv", nn::Sequential(
      conv(kCodeChannels, 64, 3), SyncedBatchNorm1d(64), leaky(),
      nn::ConvTranspose1d(nn::ConvTranspose1dOptions(64, 64, 4).stride(2).padding(1)),
      SyncedBatchNorm1d(64), leaky(),
      conv(64, 32, 3), SyncedBatchNorm1d(32), leaky(),
      conv(32, ted10::kPoseDims, 3)));
}

torch::Tensor PoseAutoencoderImpl::encode(const torch::Tensor& poses) {
  auto features = encoder_conv_->forward(poses.transpose(1, 2));
  return encoder_fc_->forward(features.flatten(1));
}

torch::Tensor PoseAutoencoderImpl::decode(const torch::Tensor& latent) {
  auto features = decoder_fc_->forward(latent).view({-1, kCodeChannels, kHalfFrames});
  return decoder_conv_->forward(features).transpose(1, 2);
}

torch::Tensor PoseAutoencoderImpl::reconstruction_loss(const torch::Tensor& reconstructed,
                                                       const torch::Tensor& target, double velocity_weight) {
  auto l1 = torch::l1_loss(reconstructed, target);
  auto velocity = [](const torch::Tensor& p) { return p.narrow(1, 1, p.size(1) - 1) - p.narrow(1, 0, p.size(1) - 1); };
  return l1 + velocity_weight * torch::l1_loss(velocity(reconstructed), velocity(target));
}

}  // namespace gesturegen
