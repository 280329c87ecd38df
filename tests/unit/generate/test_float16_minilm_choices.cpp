// The Blender extension carries MiniLM in float16 (half the zip); the CLI reads the float32 file.
// Their embeddings agree within 0.999 cosine (MiniLmReference) and 1e-4 of libtorch
// (RuntimeMiniLmReal), but what a user sees is the choices made from them, so these must be the
// same: on the test speech, each word the bundled model's word retrieval replaces (and by which
// vocabulary word), and each gesture-dictionary entry a similar phrase plays. Skipped without
// both MiniLM files (scripts/setup.sh makes them).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <tuple>

#include "core/generate/clip_generation.h"
#include "core/gesture_dictionary/phrase_matching.h"
#include "core/runtime/minilm_file.h"
#include "core/runtime/runtime_model.h"
#include "core/runtime/word_features.h"
#include "core/text/word_alone_features.h"
#include "test_support/minilm_weights.h"

using namespace gesturegen;

namespace {

// The sentences the add-on and dictionary tests speak, and one with a synonym of an entry.
const char* const kSpeech =
    "Thank you all for coming tonight it was lovely I must go now so goodbye "
    "If you want a taxi the rank is over there just past the bridge "
    "Will I come back next year Well of course I would love to see you all again "
    "They built a huge wall around the old city and the cat sat on the little mat by the door "
    "We point over there and then we come back home to sit by a warm fire";

std::vector<std::string> speech_words() {
  std::istringstream in(kSpeech);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

// Which vocabulary word each spoken word is gestured with (-1: its own feature).
std::vector<int> retrieved(const TextFeaturiser& featuriser, const std::vector<std::string>& words,
                           const WordRetrieval& retrieval) {
  const std::vector<float> chosen = frame_word_feature_values(featuriser, {words}, retrieval);
  const std::vector<TextFeature> vocabulary = word_alone_features(featuriser, retrieval.vocabulary);
  const std::vector<TextFeature> own = word_alone_features(featuriser, words);
  std::vector<int> out;
  for (size_t w = 0; w < words.size(); ++w) {
    const float* row = chosen.data() + w * kTextFeatureDims;
    auto same = [&](const TextFeature& f) {
      for (int i = 0; i < kTextFeatureDims; ++i)
        if (row[i] != f[size_t(i)]) return false;
      return true;
    };
    int index = -1;
    for (size_t v = 0; v < vocabulary.size() && index < 0; ++v)
      if (same(vocabulary[v]) && !same(own[w])) index = int(v);
    out.push_back(index);
  }
  return out;
}

GestureDictionary entries(const std::vector<std::string>& phrases) {
  GestureDictionary dictionary;
  for (const std::string& phrase : phrases) {
    DictionaryEntry entry;
    entry.phrase = phrase;
    dictionary.entries.push_back(entry);
  }
  return dictionary;
}

}  // namespace

TEST(Float16MiniLm, MakesTheFloat32FilesChoicesOnTheTestSpeech) {
  REQUIRE_MINILM_WEIGHTS(f32_path, "minilm.safetensors");
  REQUIRE_MINILM_WEIGHTS(f16_path, "minilm-f16.safetensors");
  // Kept for the process: word_alone_features knows a featuriser by its address.
  static const auto f32 = runtime::make_minilm_featuriser(runtime::load_minilm_file(*f32_path));
  static const auto f16 = runtime::make_minilm_featuriser(runtime::load_minilm_file(*f16_path));
  const WordRetrieval retrieval = word_retrieval_of(runtime::RuntimeModel::read(default_model_path())->config());
  ASSERT_TRUE(retrieval.enabled()) << "the bundled model retrieves words";
  const std::vector<std::string> words = speech_words();

  const std::vector<int> by_f32 = retrieved(*f32, words, retrieval), by_f16 = retrieved(*f16, words, retrieval);
  // The same choice, or one of two vocabulary words MiniLM cannot tell apart: it is uncased, so
  // "we" and "We" have one feature, and which of an exact tie float16's rounding puts first does
  // not change what the model reads.
  const std::vector<TextFeature> vocabulary = word_alone_features(*f32, retrieval.vocabulary);
  auto same_meaning = [&](int i, int j) {
    if (i < 0 || j < 0) return i == j;
    double dot = 0;
    for (int d = 0; d < kTextFeatureDims; ++d) dot += double(vocabulary[size_t(i)][size_t(d)]) * vocabulary[size_t(j)][size_t(d)];
    return dot > 0.9999;
  };
  int replaced = 0, tied = 0;
  for (size_t w = 0; w < words.size(); ++w) {
    EXPECT_TRUE(same_meaning(by_f16[w], by_f32[w]))
        << words[w] << ": float32 takes " << (by_f32[w] < 0 ? "its own" : retrieval.vocabulary[size_t(by_f32[w])])
        << ", float16 " << (by_f16[w] < 0 ? "its own" : retrieval.vocabulary[size_t(by_f16[w])]);
    replaced += by_f32[w] >= 0;
    tied += by_f32[w] != by_f16[w];
  }
  std::cout << "word retrieval: " << replaced << " of " << words.size() << " spoken words take a vocabulary word's "
            << "feature, the same with both files (" << tied << " between two spellings of one word)\n";
  EXPECT_GT(replaced, 0) << "the test would show nothing";

  std::vector<SpokenWord> spoken;
  for (size_t w = 0; w < words.size(); ++w) spoken.push_back({words[w], int(4 * w), int(4 * w + 4)});
  const GestureDictionary dictionary = entries({"enormous", "farewell", "over there", "of course", "happy"});
  const std::vector<PhraseMatch> a = match_phrases(dictionary, spoken, f32.get());
  const std::vector<PhraseMatch> b = match_phrases(dictionary, spoken, f16.get());
  ASSERT_EQ(a.size(), b.size());
  int similar = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::tie(a[i].entry, a[i].first_word, a[i].word_count, a[i].said),
              std::tie(b[i].entry, b[i].first_word, b[i].word_count, b[i].said));
    EXPECT_NEAR(a[i].similarity, b[i].similarity, 1e-3);
    similar += !a[i].said;
  }
  std::cout << "dictionary: " << a.size() << " matches (" << similar << " similar), the same with both files\n";
  EXPECT_GT(similar, 0) << "huge for enormous, goodbye for farewell";
}
