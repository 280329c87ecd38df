#include "core/model/audio_encoder.h"

#include "core/data/dataset.h"
#include "core/model/batch_dropout_layers.h"

namespace gesturegen {

namespace nn = torch::nn;
namespace F = torch::nn::functional;

int64_t parameter_count(const nn::Module& module) {
  int64_t count = 0;
  for (const auto& p : module.parameters()) count += p.numel();
  return count;
}

ConvNormImpl::ConvNormImpl(int64_t in, int64_t out, int64_t stride) {
  conv_ = register_module("conv", nn::Conv1d(nn::Conv1dOptions(in, out, 3).stride(stride).padding(1)));
  norm_ = register_module("norm", SyncedBatchNorm1d(out));
}

torch::Tensor ConvNormImpl::forward(const torch::Tensor& x) {
  return F::leaky_relu(norm_->forward(conv_->forward(x)), F::LeakyReLUFuncOptions().negative_slope(0.2));
}

torch::Tensor scale_log_mel(const torch::Tensor& log_mel_db) { return log_mel_db / 40.0 + 1.0; }

namespace {

torch::Tensor resample_time(const torch::Tensor& x, int64_t frames) {  // B × C × T → B × C × frames
  if (x.size(2) == frames) return x;
  return F::interpolate(x, F::InterpolateFuncOptions().size(std::vector<int64_t>{frames})
                               .mode(torch::kLinear).align_corners(false));
}

// Transformer over a token sequence (B × T × in) → (B × T × out), with learned positions.
class TokenTransformerImpl : public nn::Module {
 public:
  TokenTransformerImpl(int64_t in, int64_t out, int64_t tokens, const TransformerConfig& c) {
    input_ = register_module("input", nn::Linear(in, c.model_dims));
    positions_ = register_parameter("positions", torch::randn({tokens, 1, c.model_dims}) * 0.02);
    encoder_ = register_module("encoder", nn::TransformerEncoder(nn::TransformerEncoderOptions(
        nn::TransformerEncoderLayerOptions(c.model_dims, c.heads).dim_feedforward(c.feedforward_dims)
            .dropout(c.dropout).activation(torch::kGELU), c.layers)));
    norm_ = register_module("norm", nn::LayerNorm(nn::LayerNormOptions({c.model_dims})));
    output_ = register_module("output", nn::Linear(c.model_dims, out));
  }
  torch::Tensor forward(const torch::Tensor& tokens_btc) {
    auto x = input_->forward(tokens_btc).transpose(0, 1) + positions_;  // T × B × D
    x = norm_->forward(transformer_with_batch_dropout(encoder_, x));
    return output_->forward(x.transpose(0, 1));
  }
 private:
  nn::Linear input_{nullptr}, output_{nullptr};
  torch::Tensor positions_;
  nn::TransformerEncoder encoder_{nullptr};
  nn::LayerNorm norm_{nullptr};
};
TORCH_MODULE(TokenTransformer);

// The UNet (and, with a bottleneck transformer, the Mixed) encoder.
class UNetAudioEncoderImpl : public AudioEncoderImpl {
 public:
  UNetAudioEncoderImpl(const UNetConfig& unet, int64_t feature_dims, const TransformerConfig* bottleneck) {
    pre_ = register_module("pre_extractor", nn::Sequential());
    for (int64_t i = 0; i < unet.pre_layers; ++i)
      pre_->push_back(ConvNorm(i == 0 ? kMels : unet.pre_channels, unet.pre_channels));
    const auto& ch = unet.channels;
    std::vector<int64_t> lengths = {kSegmentFrames};
    for (size_t i = 0; i < ch.size(); ++i) {
      // Level 0 keeps 34 frames; every deeper level halves (stride 2, kernel 3, padding 1).
      down_.push_back(register_module("down" + std::to_string(i),
                                      ConvNorm(i == 0 ? unet.pre_channels : ch[i - 1], ch[i], i == 0 ? 1 : 2)));
      if (i > 0) lengths.push_back((lengths.back() - 1) / 2 + 1);
    }
    for (size_t i = ch.size() - 1; i >= 1; --i)
      up_.push_back(register_module("up" + std::to_string(i - 1), ConvNorm(ch[i] + ch[i - 1], ch[i - 1])));
    if (bottleneck)
      bottleneck_ = register_module("bottleneck_transformer",
                                    TokenTransformer(ch.back(), ch.back(), lengths.back(), *bottleneck));
    head_ = register_module("head", nn::Conv1d(nn::Conv1dOptions(ch[0], feature_dims, 1)));
  }

  torch::Tensor forward(const torch::Tensor& log_mel) override {
    auto x = resample_time(pre_->forward(scale_log_mel(log_mel)), kSegmentFrames);
    std::vector<torch::Tensor> skips;
    for (size_t i = 0; i < down_.size(); ++i) {
      x = down_[i]->forward(x);
      skips.push_back(x);
    }
    if (bottleneck_) x = x + bottleneck_->forward(x.transpose(1, 2)).transpose(1, 2);
    for (size_t j = 0; j < up_.size(); ++j) {
      const auto& skip = skips[skips.size() - 2 - j];
      x = up_[j]->forward(torch::cat({resample_time(x, skip.size(2)), skip}, 1));
    }
    return head_->forward(x).transpose(1, 2);  // B × 34 × F
  }

 private:
  nn::Sequential pre_{nullptr};
  std::vector<ConvNorm> down_, up_;
  TokenTransformer bottleneck_{nullptr};
  nn::Conv1d head_{nullptr};
};

class ASTAudioEncoderImpl : public AudioEncoderImpl {
 public:
  ASTAudioEncoderImpl(const TransformerConfig& c, int64_t feature_dims) {
    // One token per pose frame: (70 − 4) / 2 + 1 = 34 time positions over the full mel range.
    patches_ = register_module("patch_embedding", nn::Conv2d(nn::Conv2dOptions(1, c.model_dims, {kMels, 4}).stride({kMels, 2})));
    transformer_ = register_module("transformer", TokenTransformer(c.model_dims, feature_dims, kSegmentFrames, c));
  }
  torch::Tensor forward(const torch::Tensor& log_mel) override {
    auto tokens = patches_->forward(scale_log_mel(log_mel).unsqueeze(1)).squeeze(2);  // B × D × 34
    return transformer_->forward(tokens.transpose(1, 2));
  }
 private:
  nn::Conv2d patches_{nullptr};
  TokenTransformer transformer_{nullptr};
};

}  // namespace

std::shared_ptr<AudioEncoderImpl> make_audio_encoder(const GeneratorConfig& config) {
  switch (config.backbone) {
    case AudioBackbone::UNet:
      return std::make_shared<UNetAudioEncoderImpl>(config.unet, config.audio_feature_dims, nullptr);
    case AudioBackbone::Mixed:
      return std::make_shared<UNetAudioEncoderImpl>(config.mixed_unet, config.audio_feature_dims,
                                                    &config.mixed_transformer);
    case AudioBackbone::AST:
      return std::make_shared<ASTAudioEncoderImpl>(config.ast, config.audio_feature_dims);
  }
  throw std::logic_error("unknown audio backbone");
}

}  // namespace gesturegen
