#include "core/gesture_dictionary/phrase_matching.h"

#include <algorithm>

#include <Eigen/Core>

#include "core/text/utf8_text.h"

namespace gesturegen {

namespace {

using Feature = Eigen::Matrix<float, kTextFeatureDims, 1>;

Feature mean_feature(const std::vector<TextFeature>& features, size_t first, size_t count) {
  Feature sum = Feature::Zero();
  for (size_t i = first; i < first + count; ++i) sum += Eigen::Map<const Feature>(features[i].data());
  const float norm = sum.norm();
  return norm > 0 ? Feature(sum / norm) : sum;
}

// The spoken words normalised as phrase_words normalises a phrase ("" for a word that is only
// punctuation: it can never be part of a said phrase).
std::vector<std::string> normalised(const std::vector<SpokenWord>& words) {
  std::vector<std::string> out;
  for (const SpokenWord& word : words) {
    const std::vector<std::string> parts = phrase_words(word.word);
    std::string joined;
    for (const std::string& part : parts) joined += part;
    out.push_back(joined);
  }
  return out;
}

bool runs_overlap(const PhraseMatch& a, const PhraseMatch& b) {
  return a.first_word < b.first_word + b.word_count && b.first_word < a.first_word + a.word_count;
}

}  // namespace

std::vector<TextFeature> PhraseFeatures::of_phrases(const std::vector<std::vector<std::string>>& phrases) {
  std::vector<std::vector<std::string>> missing;
  for (const auto& phrase : phrases)
    if (!known_.count(phrase) && std::find(missing.begin(), missing.end(), phrase) == missing.end()) missing.push_back(phrase);
  if (!missing.empty()) {
    const std::vector<TextFeature> words = featuriser_.words_in_context(missing);
    size_t row = 0;
    for (const auto& phrase : missing) {
      const Feature mean = mean_feature(words, row, phrase.size());
      TextFeature& kept = known_[phrase];
      std::copy(mean.data(), mean.data() + kTextFeatureDims, kept.begin());
      row += phrase.size();
    }
  }
  std::vector<TextFeature> out;
  for (const auto& phrase : phrases) out.push_back(known_.at(phrase));
  return out;
}

bool looks_for_similar_phrases(const GestureDictionary& dictionary) {
  return std::any_of(dictionary.entries.begin(), dictionary.entries.end(),
                     [](const DictionaryEntry& e) { return e.enabled && e.similarity_threshold() < 1.f; });
}

std::vector<std::string> phrase_words(const std::string& text) {
  std::vector<std::string> words;
  std::string current;
  const std::string lowered = find_invalid_utf8(text) == std::string_view::npos ? lower_case(text) : text;
  std::string_view view = lowered;
  for (size_t pos = 0; pos < view.size();) {
    const char32_t c = next_code_point(view, pos);
    if (is_word_separator(c)) {
      if (!current.empty()) words.push_back(std::move(current));
      current.clear();
    } else if (!is_punctuation(c)) {
      append_utf8(current, c);
    }
  }
  if (!current.empty()) words.push_back(std::move(current));
  return words;
}

std::vector<PhraseMatch> match_phrases(const GestureDictionary& dictionary, const std::vector<SpokenWord>& words,
                                       PhraseFeatures* features) {
  std::vector<PhraseMatch> candidates;
  if (words.empty()) return candidates;
  const std::vector<std::string> spoken = normalised(words);
  const bool similar = features && looks_for_similar_phrases(dictionary);

  // Features: the spoken words in their phrases, and each entry's phrase on its own.
  std::vector<WordRange> phrases;
  std::vector<TextFeature> spoken_features, entry_features;
  if (similar) {
    phrases = context_phrases(words);
    std::vector<std::vector<std::string>> texts;
    for (const WordRange& range : phrases) {
      auto& text = texts.emplace_back();
      for (size_t w = range.begin; w < range.end; ++w) text.push_back(words[w].word);
    }
    spoken_features = features->featuriser().words_in_context(texts);
    std::vector<std::vector<std::string>> entry_texts;
    for (const DictionaryEntry& entry : dictionary.entries) entry_texts.push_back(phrase_words(entry.phrase));
    entry_features = features->of_phrases(entry_texts);
  }

  for (size_t e = 0; e < dictionary.entries.size(); ++e) {
    const DictionaryEntry& entry = dictionary.entries[e];
    if (!entry.enabled) continue;
    const std::vector<std::string> target = phrase_words(entry.phrase);
    const size_t n = target.size();
    if (n == 0 || n > words.size()) continue;
    const Feature key = similar ? Feature(Eigen::Map<const Feature>(entry_features[e].data())) : Feature::Zero();
    auto similarity_at = [&](size_t first) { return similar ? mean_feature(spoken_features, first, n).dot(key) : 1.f; };
    std::vector<PhraseMatch> found;
    for (size_t first = 0; first + n <= words.size(); ++first)
      if (std::equal(target.begin(), target.end(), spoken.begin() + long(first)))
        found.push_back({e, first, n, true, similarity_at(first)});
    if (similar && entry.similarity_threshold() < 1.f)
      for (const WordRange& range : phrases)
        for (size_t first = range.begin; first + n <= range.end; ++first) {
          const float similarity = similarity_at(first);
          if (similarity >= entry.similarity_threshold()) found.push_back({e, first, n, false, similarity});
        }
    // One match per run of words: said before similar, then the most similar.
    std::stable_sort(found.begin(), found.end(), [](const PhraseMatch& a, const PhraseMatch& b) {
      return a.said != b.said ? a.said : a.similarity > b.similarity;
    });
    std::vector<PhraseMatch> kept;
    for (const PhraseMatch& match : found)
      if (std::none_of(kept.begin(), kept.end(), [&](const PhraseMatch& k) { return runs_overlap(k, match); }))
        kept.push_back(match);
    candidates.insert(candidates.end(), kept.begin(), kept.end());
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const PhraseMatch& a, const PhraseMatch& b) {
    return a.first_word != b.first_word ? a.first_word < b.first_word : a.entry < b.entry;
  });
  return candidates;
}

}  // namespace gesturegen
