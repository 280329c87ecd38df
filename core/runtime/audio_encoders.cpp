#include "core/runtime/audio_encoders.h"

#include <string>
#include <vector>

#include "core/data/dataset.h"
#include "core/runtime/transformer_layer.h"

namespace gesturegen::runtime {

Sequences scaled_log_mel(const Sequences& log_mel_db) {
  Sequences x = log_mel_db;
  x.values = (x.values.array() / 40.f + 1.f).matrix();
  return x;
}

namespace {

// Linear in → model dims, learned positions, the encoder layers, LayerNorm, Linear → out.
struct TokenTransformer {
  Linear input, output;
  Matrix positions;  // model dims × tokens
  std::vector<TransformerLayer> layers;
  LayerNorm norm;

  static TokenTransformer read(const ModelWeights& weights, int64_t in, int64_t out, int64_t tokens,
                               const TransformerConfig& c) {
    TokenTransformer t;
    t.input = Linear::read(weights, "input", in, c.model_dims);
    // Stored tokens × 1 × dims, row-major: token-major, so one token's dims are contiguous.
    const auto& p = weights.floats("positions", {tokens, 1, c.model_dims}).values;
    t.positions = Eigen::Map<const Matrix>(p.data(), c.model_dims, tokens);
    for (int64_t i = 0; i < c.layers; ++i)
      t.layers.push_back(TransformerLayer::read_torch(weights, "encoder.layers." + std::to_string(i), c.model_dims, c.heads,
                                                      c.feedforward_dims));
    t.norm = LayerNorm::read(weights, "norm", c.model_dims, 1e-5);
    t.output = Linear::read(weights, "output", c.model_dims, out);
    return t;
  }

  // Tokens as columns, `tokens` per sample.
  Matrix operator()(const Matrix& x, int64_t tokens) const {
    Matrix h = input(x);
    for (Eigen::Index b = 0; b < h.cols() / tokens; ++b) h.middleCols(b * tokens, tokens) += positions;
    for (const TransformerLayer& layer : layers) h = layer(h, tokens);
    norm.apply(h);
    return output(h);
  }
};

class UNetAudioEncoder : public AudioEncoder {
 public:
  UNetAudioEncoder(const ModelWeights& weights, const UNetConfig& unet, int64_t feature_dims,
                   const TransformerConfig* bottleneck) {
    for (int64_t i = 0; i < unet.pre_layers; ++i)
      pre_.push_back(ConvNorm::read(weights, "pre_extractor." + std::to_string(i), i == 0 ? kMels : unet.pre_channels,
                                    unet.pre_channels, 1));
    const auto& ch = unet.channels;
    int64_t length = kSegmentFrames;
    for (size_t i = 0; i < ch.size(); ++i) {
      // Level 0 keeps 34 frames; every deeper one halves them (stride 2).
      down_.push_back(ConvNorm::read(weights, "down" + std::to_string(i), i == 0 ? unet.pre_channels : ch[i - 1], ch[i],
                                     i == 0 ? 1 : 2));
      if (i > 0) length = (length - 1) / 2 + 1;
    }
    for (size_t i = ch.size() - 1; i >= 1; --i)
      up_.push_back(ConvNorm::read(weights, "up" + std::to_string(i - 1), ch[i] + ch[i - 1], ch[i - 1], 1));
    if (bottleneck) {
      bottleneck_ = std::make_unique<TokenTransformer>(
          TokenTransformer::read(weights.scoped("bottleneck_transformer."), ch.back(), ch.back(), length, *bottleneck));
      bottleneck_tokens_ = length;
    }
    head_ = Conv1d::read(weights, "head", ch[0], feature_dims, 1, 1, 0);
  }

  Sequences encode(const Sequences& log_mel_db) const override {
    Sequences x = scaled_log_mel(log_mel_db);
    for (const ConvNorm& layer : pre_) x = layer(x);
    x = resample_frames(x, kSegmentFrames);
    std::vector<Sequences> skips;
    for (const ConvNorm& layer : down_) {
      x = layer(x);
      skips.push_back(x);
    }
    if (bottleneck_) x.values += (*bottleneck_)(x.values, bottleneck_tokens_);
    for (size_t j = 0; j < up_.size(); ++j) {
      const Sequences& skip = skips[skips.size() - 2 - j];
      x = up_[j](stack_channels(resample_frames(x, skip.frames), skip));
    }
    return head_(x);
  }

 private:
  std::vector<ConvNorm> pre_, down_, up_;
  std::unique_ptr<TokenTransformer> bottleneck_;
  int64_t bottleneck_tokens_ = 0;
  Conv1d head_;
};

class ASTAudioEncoder : public AudioEncoder {
 public:
  ASTAudioEncoder(const ModelWeights& weights, const TransformerConfig& c, int64_t feature_dims) {
    // The patch embedding is a Conv2d whose kernel spans all 128 mels: along time, a Conv1d over
    // the mels as channels (kernel 4, stride 2: (70 − 4) / 2 + 1 = 34 tokens).
    patches_ = Conv1d::from_torch(weights.float_data("patch_embedding.weight", {c.model_dims, 1, kMels, 4}),
                                  weights.float_data("patch_embedding.bias", {c.model_dims}), kMels, c.model_dims, 4, 2, 0);
    transformer_ = TokenTransformer::read(weights.scoped("transformer."), c.model_dims, feature_dims, kSegmentFrames, c);
  }

  Sequences encode(const Sequences& log_mel_db) const override {
    const Sequences tokens = patches_(scaled_log_mel(log_mel_db));
    return {transformer_(tokens.values, tokens.frames), tokens.batch, tokens.frames};
  }

 private:
  Conv1d patches_;
  TokenTransformer transformer_;
};

}  // namespace

std::unique_ptr<AudioEncoder> read_audio_encoder(const ModelWeights& weights, const GeneratorConfig& config) {
  switch (config.backbone) {
    case AudioBackbone::UNet:
      return std::make_unique<UNetAudioEncoder>(weights, config.unet, config.audio_feature_dims, nullptr);
    case AudioBackbone::Mixed:
      return std::make_unique<UNetAudioEncoder>(weights, config.mixed_unet, config.audio_feature_dims, &config.mixed_transformer);
    case AudioBackbone::AST:
      return std::make_unique<ASTAudioEncoder>(weights, config.ast, config.audio_feature_dims);
  }
  throw std::logic_error("unknown audio backbone");
}

}  // namespace gesturegen::runtime
