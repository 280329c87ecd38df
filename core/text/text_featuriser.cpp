#include "core/text/text_featuriser.h"

#include <cmath>

#include "core/text/fnv1a_hash.h"
#include "core/text/frame_alignment.h"
#include "core/text/utf8_text.h"

namespace gesturegen {

namespace {

constexpr double kUnigramWeight = 1.0;
constexpr double kBigramWeight = 0.5;
constexpr char kBigramSeparator = static_cast<char>(0xFF);

}  // namespace

std::vector<TextFeature> TextFeaturiser::words_in_context(const std::vector<std::vector<std::string>>& phrases) const {
  std::vector<TextFeature> features;
  for (const auto& phrase : phrases)
    for (const auto& word : phrase) features.push_back(featurise({word}));
  return features;
}

std::vector<TextFeature> TextFeaturiser::featurise_all(const std::vector<std::vector<std::string>>& segments) const {
  std::vector<TextFeature> features;
  features.reserve(segments.size());
  for (const auto& words : segments) features.push_back(featurise(words));
  return features;
}

HashedTextFeaturiser::Bucket HashedTextFeaturiser::bucket_of(std::string_view key) {
  const uint64_t h = fnv1a_64(key);
  const uint64_t folded = (h >> 32) ^ (h & 0xFFFFFFFFull);
  return {static_cast<int>(folded % kTextFeatureDims), (h >> 63) ? -1.0f : 1.0f};
}

TextFeature HashedTextFeaturiser::featurise(const std::vector<std::string>& words) const {
  std::vector<std::string> tokens;  // step 2: no two neighbours equal
  for (const std::string& word : words) {
    std::string token = lower_case(word);
    if (tokens.empty() || tokens.back() != token) tokens.push_back(std::move(token));
  }

  std::array<double, kTextFeatureDims> sum{};
  auto add = [&sum](std::string_view key, double weight) {
    const Bucket bucket = bucket_of(key);
    sum[static_cast<size_t>(bucket.index)] += weight * bucket.sign;
  };
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (tokens[i] == kPadToken) continue;
    add(tokens[i], kUnigramWeight);
    if (i + 1 < tokens.size() && tokens[i + 1] != kPadToken)
      add(tokens[i] + kBigramSeparator + tokens[i + 1], kBigramWeight);
  }

  double squared_length = 0;
  for (const double value : sum) squared_length += value * value;
  TextFeature feature{};
  if (squared_length > 0) {
    const double length = std::sqrt(squared_length);
    for (size_t d = 0; d < feature.size(); ++d) feature[d] = static_cast<float>(sum[d] / length);
  }
  return feature;
}

}  // namespace gesturegen
