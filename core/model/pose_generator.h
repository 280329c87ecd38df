#pragma once
// The pose generation network G (DESIGN §5, paper §3.4, Fig. 3): ŷ = D_p(V_{n1} ⊕ U ⊕ P).
//   U = E_a(log-Mel)            B × 34 × audio_feature_dims (audio_encoder.h)
//   P = E_s(seed, mask)         B × seed_feature_dims: a linear layer over the l_seed = 4 seed
//                               frames (B × 4 × 27, mean-subtracted dir-vecs, dataset frame)
//                               and a mask (B: 1 = a seed is given, 0 = none, seed zeros)
//   V_{n1}                      B × latent (the dictionary's output); absent when the config
//                               has no dictionary (the Speech2Gesture ablation)
// V and P are broadcast over the 34 frames and concatenated with U per frame; the decoder is a
// 1-D conv stack that outputs B × 34 × 27 mean-subtracted dir-vecs (add_mean_pose undoes it).
#include <torch/torch.h>

#include "core/model/audio_encoder.h"
#include "core/model/model_config.h"

namespace gesturegen {

class PoseGeneratorImpl : public torch::nn::Module {
 public:
  PoseGeneratorImpl(const GeneratorConfig& config, int64_t value_dims /* 0 = no dictionary */);
  torch::Tensor forward(const torch::Tensor& log_mel, const torch::Tensor& seed, const torch::Tensor& seed_mask,
                        const torch::Tensor& dictionary_value /* undefined without a dictionary */);
  // forward() in its two halves, for long-form generation, which encodes every unit's audio in
  // one batch and decodes unit by unit (only the seed chains the units):
  //   encode_audio  U = E_a(log-Mel), B × 34 × audio_feature_dims
  //   decode        D_p(V_{n1} ⊕ U ⊕ E_s(seed, mask)), B × 34 × 27
  torch::Tensor encode_audio(const torch::Tensor& log_mel);
  torch::Tensor decode(const torch::Tensor& audio_features, const torch::Tensor& seed, const torch::Tensor& seed_mask,
                       const torch::Tensor& dictionary_value);

  std::shared_ptr<AudioEncoderImpl> audio_encoder() { return audio_encoder_; }
  torch::nn::Linear& seed_encoder() { return seed_encoder_; }
  torch::nn::Sequential& decoder() { return decoder_; }

 private:
  int64_t seed_frames_, value_dims_;
  std::shared_ptr<AudioEncoderImpl> audio_encoder_;
  torch::nn::Linear seed_encoder_{nullptr};
  torch::nn::Sequential decoder_{nullptr};
};
TORCH_MODULE(PoseGenerator);

}  // namespace gesturegen
