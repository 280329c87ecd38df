#include "core/train/frame_word_features.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "core/text/frame_alignment.h"
#include "core/train/text_featuriser_choice.h"

namespace gesturegen {

namespace {

bool is_pad(const std::string& word) { return word.empty() || word == kPadToken; }

}  // namespace

torch::Tensor frame_word_features(const TextFeaturiser& featuriser,
                                  const std::vector<std::vector<std::string>>& frame_words) {
  // One cache per featuriser for the process: the vocabulary of a corpus is small (hundreds of
  // words) and every batch of every epoch asks for the same words again.
  static std::mutex mutex;
  static std::map<std::pair<const TextFeaturiser*, std::string>, TextFeature> cache;
  const int64_t batch = int64_t(frame_words.size());
  const int64_t frames = batch ? int64_t(frame_words[0].size()) : 0;
  auto out = torch::zeros({batch, frames, kTextFeatureDims});
  std::lock_guard<std::mutex> lock(mutex);
  std::vector<std::string> missing;
  for (const auto& segment : frame_words)
    for (const auto& word : segment)
      if (!is_pad(word) && !cache.count({&featuriser, word})) missing.push_back(word);
  if (!missing.empty()) {
    std::sort(missing.begin(), missing.end());
    missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
    std::vector<std::vector<std::string>> alone;
    for (const auto& word : missing) alone.push_back({word});
    const std::vector<TextFeature> features = featuriser.featurise_all(alone);
    for (size_t i = 0; i < missing.size(); ++i) cache[{&featuriser, missing[i]}] = features[i];
  }
  float* data = out.data_ptr<float>();
  for (int64_t b = 0; b < batch; ++b) {
    if (int64_t(frame_words[size_t(b)].size()) != frames)
      throw std::invalid_argument("frame_word_features: segments of different lengths");
    for (int64_t t = 0; t < frames; ++t) {
      const std::string& word = frame_words[size_t(b)][size_t(t)];
      if (is_pad(word)) continue;
      const TextFeature& f = cache.at({&featuriser, word});
      std::copy(f.begin(), f.end(), data + (b * frames + t) * kTextFeatureDims);
    }
  }
  return out;
}

void attach_word_features(SegmentInputs& inputs, const std::vector<std::vector<std::string>>& frame_words,
                          const ModelConfig& config, const std::string& who) {
  if (config.generator.word_feature_dims <= 0) return;
  const auto featuriser = text_featuriser_for(config.text_features, who);
  inputs.word_features = frame_word_features(*featuriser, frame_words);
}

}  // namespace gesturegen
