#include "core/text/word_alone_features.h"

#include <algorithm>
#include <map>
#include <mutex>

namespace gesturegen {

namespace {

std::mutex known_mutex;
std::map<const TextFeaturiser*, std::map<std::string, TextFeature>> known_by_featuriser;  // under known_mutex

// featurise_all(segments) and, in the same call, every word of `words` that `known` lacks alone,
// which it then holds. Under known_mutex.
std::vector<TextFeature> featurise_keeping_words(const TextFeaturiser& featuriser, std::vector<std::vector<std::string>> segments,
                                                 const std::vector<std::string>& words,
                                                 std::map<std::string, TextFeature>& known) {
  std::vector<std::string> missing;
  for (const std::string& word : words)
    if (!word.empty() && !known.count(word)) missing.push_back(word);
  std::sort(missing.begin(), missing.end());
  missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
  const size_t first_word = segments.size();
  if (segments.empty() && missing.empty()) return {};
  for (const std::string& word : missing) segments.push_back({word});
  std::vector<TextFeature> features = featuriser.featurise_all(segments);
  for (size_t i = 0; i < missing.size(); ++i) known.emplace(missing[i], features[first_word + i]);
  features.resize(first_word);
  return features;
}

}  // namespace

std::vector<TextFeature> word_alone_features(const TextFeaturiser& featuriser, const std::vector<std::string>& words) {
  std::lock_guard<std::mutex> lock(known_mutex);
  std::map<std::string, TextFeature>& known = known_by_featuriser[&featuriser];
  featurise_keeping_words(featuriser, {}, words, known);
  std::vector<TextFeature> out;
  out.reserve(words.size());
  for (const std::string& word : words) out.push_back(word.empty() ? TextFeature{} : known.at(word));
  return out;
}

std::vector<TextFeature> featurise_all_with_words_alone(const TextFeaturiser& featuriser,
                                                        const std::vector<std::vector<std::string>>& segments,
                                                        const std::vector<std::string>& words) {
  std::lock_guard<std::mutex> lock(known_mutex);
  return featurise_keeping_words(featuriser, segments, words, known_by_featuriser[&featuriser]);
}

}  // namespace gesturegen
