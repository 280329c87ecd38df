#include "core/bench/speech_words.h"

#include <cmath>
#include <random>

#include "core/text/frame_alignment.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

std::vector<std::string> speech_word_stream(int64_t frames, uint64_t seed) {
  constexpr int kVocabulary = 5000;
  std::vector<double> weights(kVocabulary);
  for (int i = 0; i < kVocabulary; ++i) weights[size_t(i)] = 1.0 / std::pow(double(i + 1), 1.1);
  std::mt19937_64 rng(seed);
  std::discrete_distribution<int> word(weights.begin(), weights.end());
  std::uniform_int_distribution<int> held(3, 9), pause(3, 15);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<std::string> stream;
  stream.reserve(size_t(frames) + 32);
  while (int64_t(stream.size()) < frames) {
    if (uniform(rng) < 0.12) stream.insert(stream.end(), size_t(pause(rng)), kPadToken);
    stream.insert(stream.end(), size_t(held(rng)), "w" + std::to_string(word(rng)));
  }
  stream.resize(size_t(frames));
  return stream;
}

Transcript speech_transcript(double seconds, uint64_t seed) {
  const std::vector<std::string> stream = speech_word_stream(int64_t(std::ceil(seconds * 15.0)), seed);
  Transcript words;
  for (size_t f = 0; f < stream.size();) {
    size_t end = f + 1;
    while (end < stream.size() && stream[end] == stream[f]) ++end;
    if (stream[f] != kPadToken) words.push_back({stream[f], double(f) / 15.0, double(end) / 15.0});
    f = end;
  }
  return words;
}

torch::Tensor speech_text_features(int64_t count, int64_t stride, uint64_t seed) {
  constexpr int64_t kWindow = 34;
  const std::vector<std::string> stream = speech_word_stream((count - 1) * stride + kWindow, seed);
  const HashedTextFeaturiser featuriser;
  torch::Tensor features = torch::empty({count, kTextFeatureDims});
  float* out = features.data_ptr<float>();
  for (int64_t i = 0; i < count; ++i) {
    const auto first = stream.begin() + i * stride;
    const TextFeature x = featuriser.featurise(std::vector<std::string>(first, first + kWindow));
    std::copy(x.begin(), x.end(), out + i * kTextFeatureDims);
  }
  return features;
}

void fill_with_speech_keys(DictionaryNetworkImpl& dictionary, uint64_t seed) {
  torch::NoGradGuard no_grad;
  const int64_t slots = dictionary.keys().size(0);
  constexpr int64_t kBlock = 65536;  // features of a block at a time: 1 M windows need no 1.5 GB matrix
  for (int64_t start = 0; start < slots; start += kBlock) {
    const int64_t count = std::min(kBlock, slots - start);
    // Each block's windows come from a stream of its own (as from another talk).
    const torch::Tensor text = speech_text_features(count, 10, seed + uint64_t(start / kBlock));
    const torch::Tensor keys = torch::nn::functional::normalize(
        torch::nn::functional::linear(text, dictionary.query_encoder()->weight, dictionary.query_encoder()->bias),
        torch::nn::functional::NormalizeFuncOptions().dim(1));
    dictionary.keys().narrow(0, start, count).copy_(keys);
  }
  // Every slot now holds a training pair's key, written by no clip of any dataset here.
  dictionary.slot_clip().fill_(kUnknownWriter);
}

}  // namespace gesturegen
