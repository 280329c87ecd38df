#include "core/runtime/word_features.h"

#include <algorithm>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <Eigen/Dense>

#include "core/text/frame_alignment.h"
#include "core/text/word_alone_features.h"

namespace gesturegen {

namespace {

bool is_pad(const std::string& word) { return word.empty() || word == kPadToken; }

}  // namespace

WordRetrieval word_retrieval_of(const ModelConfig& config) {
  return {config.generator.word_vocabulary, config.generator.word_retrieval_similarity, nullptr};
}

std::vector<TextFeature> word_vocabulary_features(const TextFeaturiser& featuriser, const WordRetrieval& retrieval) {
  return word_alone_features(featuriser, retrieval.vocabulary);
}

namespace {

// What one featuriser with one retrieval rule gives each word, kept for the process: the
// vocabulary of a corpus is small (hundreds of words), every batch of every epoch and every
// unit of a clip asks for the same words again, and a word's feature (its own or the one it
// retrieves) never changes. A word's own feature comes from word_alone_features, which the
// gesture dictionary's similar phrases read too.
class WordFeatureTable {
 public:
  WordFeatureTable(const TextFeaturiser& featuriser, const WordRetrieval& retrieval)
      : featuriser_(featuriser), retrieval_(retrieval) {
    for (size_t i = 0; i < retrieval.vocabulary.size(); ++i) known_.emplace(retrieval.vocabulary[i], i);  // the first wins
  }

  // Makes sure every word of `words` has its feature; `recorded` are the vocabulary's features
  // from the model file, or null. A vocabulary word takes its recorded row, which is its own
  // feature alone: only the words outside the vocabulary go through the featuriser.
  void add(std::vector<std::string> words, const std::vector<TextFeature>* recorded) {
    if (recorded)
      for (const std::string& w : words)
        if (const auto k = known_.find(w); k != known_.end()) feature_.emplace(w, (*recorded)[k->second]);
    words.erase(std::remove_if(words.begin(), words.end(), [&](const std::string& w) { return feature_.count(w) > 0; }),
                words.end());
    if (words.empty()) return;
    std::sort(words.begin(), words.end());
    words.erase(std::unique(words.begin(), words.end()), words.end());
    // The vocabulary's own features are wanted only once a word outside it comes: a transcript
    // of known words (or none) never pays for featurising the whole vocabulary.
    const bool retrieves = retrieval_.enabled() &&
                           std::any_of(words.begin(), words.end(), [&](const std::string& w) { return !known_.count(w); });
    if (retrieves && vocabulary_features_.empty()) {
      vocabulary_features_ = recorded ? *recorded : word_vocabulary_features(featuriser_, retrieval_);
      vocabulary_columns_.resize(kTextFeatureDims, Eigen::Index(vocabulary_features_.size()));
      for (size_t v = 0; v < vocabulary_features_.size(); ++v)
        vocabulary_columns_.col(Eigen::Index(v)) =
            Eigen::Map<const Eigen::VectorXf>(vocabulary_features_[v].data(), kTextFeatureDims).cast<double>();
    }
    const std::vector<TextFeature> own = word_alone_features(featuriser_, words);
    // Every new word's cosine with every vocabulary word in one product (the features are unit
    // length or zero, so a dot product is the cosine): 81 words of a minute's speech against 158
    // vocabulary words took 7 ms word by word.
    Eigen::MatrixXd cosines;
    if (retrieves) {
      Eigen::MatrixXd spoken(kTextFeatureDims, Eigen::Index(words.size()));
      for (size_t i = 0; i < words.size(); ++i)
        spoken.col(Eigen::Index(i)) = Eigen::Map<const Eigen::VectorXf>(own[i].data(), kTextFeatureDims).cast<double>();
      cosines = vocabulary_columns_.transpose() * spoken;
    }
    for (size_t i = 0; i < words.size(); ++i)
      feature_.emplace(words[i], retrieves ? chosen(words[i], own[i], cosines.col(Eigen::Index(i))) : own[i]);
  }

  const TextFeature& at(const std::string& word) const { return feature_.at(word); }

 private:
  // The feature a word is gestured with: its own, or that of the known word it retrieves, from
  // its cosine with each vocabulary word.
  TextFeature chosen(const std::string& word, const TextFeature& own, const Eigen::VectorXd& cosines) const {
    if (known_.count(word)) return own;
    Eigen::Index nearest = -1;
    for (Eigen::Index v = 0; v < cosines.size(); ++v)
      if (nearest < 0 || cosines[v] > cosines[nearest]) nearest = v;  // the first in vocabulary order wins a tie
    return nearest >= 0 && cosines[nearest] >= retrieval_.min_similarity ? vocabulary_features_[size_t(nearest)] : own;
  }

  const TextFeaturiser& featuriser_;
  const WordRetrieval retrieval_;
  std::map<std::string, size_t> known_;  // each vocabulary word's row
  std::vector<TextFeature> vocabulary_features_;  // in vocabulary order (the first wins a tie); made on first need
  Eigen::MatrixXd vocabulary_columns_;  // the same, one column each, for the cosines' product
  std::map<std::string, TextFeature> feature_;
};

}  // namespace

std::vector<float> frame_word_feature_values(const TextFeaturiser& featuriser,
                                             const std::vector<std::vector<std::string>>& frame_words,
                                             const WordRetrieval& retrieval) {
  static std::mutex mutex;
  using Key = std::tuple<const TextFeaturiser*, double, std::vector<std::string>>;
  static std::map<Key, std::unique_ptr<WordFeatureTable>> tables;
  const int64_t batch = int64_t(frame_words.size());
  const int64_t frames = batch ? int64_t(frame_words[0].size()) : 0;
  std::vector<std::string> words;
  for (const auto& segment : frame_words) {
    if (int64_t(segment.size()) != frames)
      throw std::invalid_argument("frame_word_features: segments of different lengths");
    for (const auto& word : segment)
      if (!is_pad(word)) words.push_back(word);
  }
  std::vector<float> out(size_t(batch * frames * kTextFeatureDims), 0.f);
  std::lock_guard<std::mutex> lock(mutex);
  // A retrieval that is off is one table whatever its vocabulary says.
  const bool retrieving = retrieval.enabled();
  Key key{&featuriser, retrieving ? retrieval.min_similarity : 0.0,
          retrieving ? retrieval.vocabulary : std::vector<std::string>{}};
  auto found = tables.find(key);
  if (found == tables.end())
    found = tables.emplace(key, std::make_unique<WordFeatureTable>(featuriser, retrieving ? retrieval : WordRetrieval{}))
                .first;
  WordFeatureTable& table = *found->second;
  table.add(std::move(words), retrieving ? retrieval.vocabulary_features.get() : nullptr);
  float* data = out.data();
  for (int64_t b = 0; b < batch; ++b)
    for (int64_t t = 0; t < frames; ++t) {
      const std::string& word = frame_words[size_t(b)][size_t(t)];
      if (is_pad(word)) continue;
      const TextFeature& f = table.at(word);
      std::copy(f.begin(), f.end(), data + (b * frames + t) * kTextFeatureDims);
    }
  return out;
}

std::vector<std::string> words_featurised_alone(const std::vector<std::vector<std::string>>& frame_words,
                                                const WordRetrieval& retrieval) {
  const bool recorded = retrieval.enabled() && retrieval.vocabulary_features;
  std::vector<std::string> words;
  for (const auto& segment : frame_words)
    for (const std::string& word : segment)
      if (!is_pad(word)) words.push_back(word);
  std::sort(words.begin(), words.end());
  words.erase(std::unique(words.begin(), words.end()), words.end());
  if (recorded) {
    std::vector<std::string> vocabulary = retrieval.vocabulary;
    std::sort(vocabulary.begin(), vocabulary.end());
    std::vector<std::string> outside;
    std::set_difference(words.begin(), words.end(), vocabulary.begin(), vocabulary.end(), std::back_inserter(outside));
    words = std::move(outside);
  }
  return words;
}

}  // namespace gesturegen
