#include "core/train/frame_word_features.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <utility>

#include "core/text/frame_alignment.h"
#include "core/train/text_featuriser_choice.h"

namespace gesturegen {

namespace {

bool is_pad(const std::string& word) { return word.empty() || word == kPadToken; }

}  // namespace

WordRetrieval word_retrieval_of(const ModelConfig& config) {
  return {config.generator.word_vocabulary, config.generator.word_retrieval_similarity};
}

torch::Tensor frame_word_features(const TextFeaturiser& featuriser,
                                  const std::vector<std::vector<std::string>>& frame_words,
                                  const WordRetrieval& retrieval) {
  // One cache per featuriser for the process: the vocabulary of a corpus is small (hundreds of
  // words) and every batch of every epoch asks for the same words again.
  static std::mutex mutex;
  static std::map<std::pair<const TextFeaturiser*, std::string>, TextFeature> cache;
  const int64_t batch = int64_t(frame_words.size());
  const int64_t frames = batch ? int64_t(frame_words[0].size()) : 0;
  auto out = torch::zeros({batch, frames, kTextFeatureDims});
  std::lock_guard<std::mutex> lock(mutex);
  const std::set<std::string> known(retrieval.vocabulary.begin(), retrieval.vocabulary.end());
  std::vector<std::string> words;  // every word asked for, and the vocabulary when some word is outside it
  for (const auto& segment : frame_words)
    for (const auto& word : segment)
      if (!is_pad(word)) words.push_back(word);
  const bool retrieving = retrieval.enabled() &&
                          std::any_of(words.begin(), words.end(), [&](const std::string& w) { return !known.count(w); });
  if (retrieving) words.insert(words.end(), retrieval.vocabulary.begin(), retrieval.vocabulary.end());
  std::vector<std::string> missing;
  for (const auto& word : words)
    if (!cache.count({&featuriser, word})) missing.push_back(word);
  if (!missing.empty()) {
    std::sort(missing.begin(), missing.end());
    missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
    std::vector<std::vector<std::string>> alone;
    for (const auto& word : missing) alone.push_back({word});
    const std::vector<TextFeature> features = featuriser.featurise_all(alone);
    for (size_t i = 0; i < missing.size(); ++i) cache[{&featuriser, missing[i]}] = features[i];
  }
  // The feature a word is gestured with: its own, or the one of the known word it retrieves.
  std::map<std::string, const TextFeature*> feature_of;
  auto resolve = [&](const std::string& word) -> const TextFeature& {
    const auto found = feature_of.find(word);
    if (found != feature_of.end()) return *found->second;
    const TextFeature& own = cache.at({&featuriser, word});
    const TextFeature* chosen = &own;
    if (retrieving && !known.count(word)) {
      // The features are unit length (or zero), so a dot product is the cosine.
      double best = -2.0;
      const TextFeature* nearest = nullptr;
      for (const auto& candidate : retrieval.vocabulary) {
        const TextFeature& f = cache.at({&featuriser, candidate});
        double cosine = 0.0;
        for (size_t i = 0; i < f.size(); ++i) cosine += double(own[i]) * double(f[i]);
        if (cosine > best) {
          best = cosine;
          nearest = &f;
        }
      }
      if (nearest && best >= retrieval.min_similarity) chosen = nearest;
    }
    feature_of[word] = chosen;
    return *chosen;
  };
  float* data = out.data_ptr<float>();
  for (int64_t b = 0; b < batch; ++b) {
    if (int64_t(frame_words[size_t(b)].size()) != frames)
      throw std::invalid_argument("frame_word_features: segments of different lengths");
    for (int64_t t = 0; t < frames; ++t) {
      const std::string& word = frame_words[size_t(b)][size_t(t)];
      if (is_pad(word)) continue;
      const TextFeature& f = resolve(word);
      std::copy(f.begin(), f.end(), data + (b * frames + t) * kTextFeatureDims);
    }
  }
  return out;
}

void attach_word_features(SegmentInputs& inputs, const std::vector<std::vector<std::string>>& frame_words,
                          const ModelConfig& config, const std::string& who) {
  if (config.generator.word_feature_dims <= 0) return;
  const auto featuriser = text_featuriser_for(config.text_features, who);
  inputs.word_features = frame_word_features(*featuriser, frame_words, word_retrieval_of(config));
}

}  // namespace gesturegen
