#include "core/gesture_dictionary/phrase_matching.h"

#include <algorithm>

#include <Eigen/Core>

#include "core/text/utf8_text.h"
#include "core/text/word_alone_features.h"

namespace gesturegen {

namespace {

using Feature = Eigen::Matrix<float, kTextFeatureDims, 1>;

// The cosine of two features (unit length, or zero: a dot product is the cosine).
float cosine(const TextFeature& a, const TextFeature& b) {
  return Eigen::Map<const Feature>(a.data()).dot(Eigen::Map<const Feature>(b.data()));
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
                                       const TextFeaturiser* featuriser) {
  std::vector<PhraseMatch> candidates;
  if (words.empty()) return candidates;
  const std::vector<std::string> spoken = normalised(words);
  const bool similar = featuriser && looks_for_similar_phrases(dictionary);

  // Features: each spoken word alone, normalised as the entry's words are ("Huge," is "huge":
  // punctuation would move its feature), and each entry phrase's words alone. The per-frame word
  // features of a model take the transcript's words alone too, from the same cache, so a word
  // written the same way (a lower-case, unpunctuated transcript's every word) is featurised once.
  std::vector<WordRange> phrases;
  std::vector<TextFeature> spoken_features;
  if (similar) {
    phrases = context_phrases(words);
    spoken_features = word_alone_features(*featuriser, spoken);
  }

  for (size_t e = 0; e < dictionary.entries.size(); ++e) {
    const DictionaryEntry& entry = dictionary.entries[e];
    if (!entry.enabled) continue;
    const std::vector<std::string> target = phrase_words(entry.phrase);
    const size_t n = target.size();
    if (n == 0 || n > words.size()) continue;
    const std::vector<TextFeature> key = similar ? word_alone_features(*featuriser, target)
                                                 : std::vector<TextFeature>{};
    // A run is as similar as its least similar word to the entry's word at that place: "of the"
    // is not "of course" however alike their first words are.
    auto similarity_at = [&](size_t first) {
      float least = 1.f;
      for (size_t i = 0; similar && i < n; ++i) least = std::min(least, cosine(spoken_features[first + i], key[i]));
      return least;
    };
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
