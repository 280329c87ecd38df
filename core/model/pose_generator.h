#pragma once
// The pose generation network G (DESIGN §5, paper §3.4, Fig. 3): ŷ = D_p(V_{n1} ⊕ U ⊕ P).
//   U = E_a(log-Mel)            B × 34 × audio_feature_dims (audio_encoder.h)
//   P = E_s(seed, mask)         B × seed_feature_dims: a linear layer over the l_seed = 4 seed
//                               frames (B × 4 × 27, mean-subtracted dir-vecs, dataset frame)
//                               and a mask (B: 1 = a seed is given, 0 = none, seed zeros)
//   V_{n1}                      B × latent (the dictionary's output); absent when the config
//                               has no dictionary (the Speech2Gesture ablation)
//   W                           B × 34 × 384 with generator.word_feature_dims: the text feature
//                               of each frame's word, mapped per frame to word_feature_dims
//   R                           B × 34 × 28 with generator.retrieved_motion: per frame the
//                               retrieved motion moved to where its words are spoken (27) and
//                               the matched-word flag (1), retrieval_alignment.h
// V and P are broadcast over the 34 frames and concatenated with U (and R) per frame; the decoder
// is a 1-D conv stack that outputs B × 34 × 27 mean-subtracted dir-vecs (add_mean_pose undoes
// it), optionally through a fixed Gaussian along time (generator.output_smoothing).
#include <torch/torch.h>

#include "core/model/audio_encoder.h"
#include "core/model/model_config.h"

namespace gesturegen {

class PoseGeneratorImpl : public torch::nn::Module {
 public:
  // retrieved_dims: 0, or 28 with generator.retrieved_motion and a dictionary or with the gesture
  // memory. anchored: the retrieved input's first 27 channels (the gesture track's motion times
  // its confidence) are also added to the decoder's output, so the decoder predicts what to change
  // of the track rather than the motion itself (gesture_memory.anchored, docs/model.md).
  PoseGeneratorImpl(const GeneratorConfig& config, int64_t value_dims /* 0 = no dictionary */,
                    int64_t retrieved_dims = 0, bool anchored = false);
  // word_features: B × 34 × 384 (read when config.word_feature_dims > 0; undefined = zeros).
  torch::Tensor forward(const torch::Tensor& log_mel, const torch::Tensor& seed, const torch::Tensor& seed_mask,
                        const torch::Tensor& dictionary_value /* undefined without a dictionary */,
                        const torch::Tensor& retrieved = {} /* B × 34 × retrieved_dims */,
                        const torch::Tensor& word_features = {});
  static constexpr int64_t kRetrievedDims = 28;  // aligned motion (27) + matched flag (1)
  // forward() in its two halves, for long-form generation, which encodes every unit's audio in
  // one batch and decodes unit by unit (only the seed chains the units):
  //   encode_audio  U = E_a(log-Mel), B × 34 × audio_feature_dims
  //   decode        the decoder on V_{n1}, the retrieved motion, the word features, U and E_s(seed, mask)
  torch::Tensor encode_audio(const torch::Tensor& log_mel);
  torch::Tensor decode(const torch::Tensor& audio_features, const torch::Tensor& seed, const torch::Tensor& seed_mask,
                       const torch::Tensor& dictionary_value, const torch::Tensor& retrieved = {},
                       const torch::Tensor& word_features = {});
  // decode() in its parts, for long-form generation, which chains the seeds through the last
  // frames of each unit alone and then decodes every unit at once:
  //   unseeded_input  the decoder's input channels that no seed reaches (V, R, W, U), B × C' × 34
  //   seed_features   P = E_s(seed, mask), B × seed_feature_dims
  //   decode_input    the decoder (and the smoothing) on [unseeded ⊕ P broadcast], B × T × 27 for
  //                   T input frames
  //   decoder_reach   how many frames of a unit's end decode_input needs to give its last n
  //                   frames exactly as decode() does on all 34: n + one per 3-tap convolution
  //                   + the smoothing's radius (the frames before are off: their left edge is
  //                   the window's, not the unit's)
  torch::Tensor unseeded_input(const torch::Tensor& audio_features, const torch::Tensor& dictionary_value,
                               const torch::Tensor& retrieved = {}, const torch::Tensor& word_features = {});
  torch::Tensor seed_features(const torch::Tensor& seed, const torch::Tensor& seed_mask);
  torch::Tensor decode_input(const torch::Tensor& unseeded, const torch::Tensor& seed_features);
  int64_t decoder_reach(int64_t last_frames) const { return last_frames + decoder_reach_; }

  std::shared_ptr<AudioEncoderImpl> audio_encoder() { return audio_encoder_; }
  torch::nn::Linear& seed_encoder() { return seed_encoder_; }
  torch::nn::Sequential& decoder() { return decoder_; }
  torch::nn::Linear& word_encoder() { return word_encoder_; }  // null without word features

 private:
  int64_t seed_frames_, value_dims_, retrieved_dims_;
  bool anchored_ = false;
  int64_t decoder_reach_ = 0;  // frames the decoder and smoothing see past each side (decoder_reach)
  torch::Tensor smoothing_;  // the Gaussian taps (buffer-free: rebuilt from the config), or undefined
  std::shared_ptr<AudioEncoderImpl> audio_encoder_;
  torch::nn::Linear seed_encoder_{nullptr};
  torch::nn::Sequential decoder_{nullptr};
  torch::nn::Linear word_encoder_{nullptr};  // 384 → word_feature_dims, per frame
};
TORCH_MODULE(PoseGenerator);

}  // namespace gesturegen
