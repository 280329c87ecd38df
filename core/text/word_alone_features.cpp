#include "core/text/word_alone_features.h"

#include <algorithm>
#include <map>
#include <mutex>

namespace gesturegen {

std::vector<TextFeature> word_alone_features(const TextFeaturiser& featuriser, const std::vector<std::string>& words) {
  static std::mutex mutex;
  static std::map<const TextFeaturiser*, std::map<std::string, TextFeature>> known_by_featuriser;
  std::lock_guard<std::mutex> lock(mutex);
  std::map<std::string, TextFeature>& known = known_by_featuriser[&featuriser];
  std::vector<std::string> missing;
  for (const std::string& word : words)
    if (!word.empty() && !known.count(word)) missing.push_back(word);
  std::sort(missing.begin(), missing.end());
  missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
  if (!missing.empty()) {
    std::vector<std::vector<std::string>> alone;
    alone.reserve(missing.size());
    for (const std::string& word : missing) alone.push_back({word});
    const std::vector<TextFeature> features = featuriser.featurise_all(alone);
    for (size_t i = 0; i < missing.size(); ++i) known.emplace(missing[i], features[i]);
  }
  std::vector<TextFeature> out;
  out.reserve(words.size());
  for (const std::string& word : words) out.push_back(word.empty() ? TextFeature{} : known.at(word));
  return out;
}

}  // namespace gesturegen
