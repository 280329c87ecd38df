// Where an entry's phrase is spoken (core/gesture_dictionary/phrase_matching.h): said phrases of
// one or more words, similar phrases by the featuriser's cosine against the entry's threshold, one
// match per run of words, disabled entries never.
#include <gtest/gtest.h>

#include <cmath>

#include "core/gesture_dictionary/phrase_matching.h"
#include "tests/unit/gesture_dictionary/dictionary_fixtures.h"

namespace gesturegen {
namespace {

std::vector<SpokenWord> spoken(const std::vector<std::string>& words, int gap = 0) {
  std::vector<SpokenWord> out;
  int t = 0;
  for (const std::string& w : words) {
    out.push_back({w, t, t + 4});
    t += 4 + gap;
  }
  return out;
}

GestureDictionary entries(const std::vector<std::string>& phrases) {
  GestureDictionary dictionary;
  for (const std::string& p : phrases) dictionary.entries.push_back(test::wobbling_entry(p, 6, 2));
  return dictionary;
}

TEST(PhraseMatching, SaidPhrasesMatchWordForWordIgnoringCaseAndPunctuation) {
  const GestureDictionary dictionary = entries({"over there", "enormous"});
  const auto matches = match_phrases(dictionary, spoken({"It's", "over", "There,", "ENORMOUS!", "over", "here"}), nullptr);
  ASSERT_EQ(matches.size(), 2u);
  EXPECT_EQ(matches[0].entry, 0u);
  EXPECT_EQ(matches[0].first_word, 1u);
  EXPECT_EQ(matches[0].word_count, 2u);
  EXPECT_TRUE(matches[0].said);
  EXPECT_EQ(matches[1].entry, 1u);
  EXPECT_EQ(matches[1].first_word, 3u);
  EXPECT_EQ(matches[1].similarity, 1.f);  // no featuriser: a said phrase counts as identical
}

TEST(PhraseMatching, ASimilarWordPlaysTheEntryAboveItsThresholdAndAnUnrelatedOneDoesNot) {
  // enormous (lean 0) and huge (lean 0.75) share an axis: cosine 1 / sqrt(1 + 0.5625) = 0.8.
  static const test::AxisFeaturiser featuriser({{"enormous", {0, 0.f}}, {"huge", {0, 0.75f}}, {"tiny", {1, 0.f}}});
  GestureDictionary dictionary = entries({"enormous"});
  const auto words = spoken({"a", "huge", "and", "tiny", "house"});
  auto matches = match_phrases(dictionary, words, &featuriser);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].first_word, 1u);
  EXPECT_FALSE(matches[0].said);
  EXPECT_NEAR(matches[0].similarity, 0.8f, 1e-5f);
  dictionary.entries[0].threshold = 0.81f;
  EXPECT_TRUE(match_phrases(dictionary, words, &featuriser).empty());
  dictionary.entries[0].threshold = 0.79f;
  EXPECT_EQ(match_phrases(dictionary, words, &featuriser).size(), 1u);
  dictionary.entries[0].enabled = false;
  EXPECT_TRUE(match_phrases(dictionary, words, &featuriser).empty());
}

TEST(PhraseMatching, AMultiWordPhraseIsAsSimilarAsItsLeastSimilarWordWithinOneSpokenPhrase) {
  // "over there" vs "up there", word by word: over and up share axis 2 (leans 0 and 1, cosine
  // 1/sqrt(2)); there is itself (cosine 1). The run's similarity is the lesser, 0.707.
  static const test::AxisFeaturiser featuriser({{"over", {2, 0.f}}, {"up", {2, 1.f}}, {"there", {3, 0.f}}});
  GestureDictionary dictionary = entries({"over there"});
  dictionary.entries[0].threshold = 0.7f;
  const auto matches = match_phrases(dictionary, spoken({"look", "up", "there"}), &featuriser);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].first_word, 1u);
  EXPECT_NEAR(matches[0].similarity, 1 / std::sqrt(2.f), 1e-5f);
  dictionary.entries[0].threshold = 0.71f;
  EXPECT_TRUE(match_phrases(dictionary, spoken({"look", "up", "there"}), &featuriser).empty());
  // One word the same is not enough: "over here" shares "over" (cosine 1), but "here" is not
  // "there" (an unrelated axis, cosine 0); the mean of the two words would have given 0.5.
  dictionary.entries[0].threshold = 0.5f;
  EXPECT_TRUE(match_phrases(dictionary, spoken({"look", "over", "here"}), &featuriser).empty());
  // The same two words across a pause of a phrase's length are two phrases: no run spans them.
  EXPECT_TRUE(match_phrases(dictionary, spoken({"look", "up", "there"}, kPhrasePauseFrames), &featuriser).empty());
}

TEST(PhraseMatching, AnEntryMatchesARunOfWordsOnceThoughItIsSaidAndSimilarThere) {
  static const test::AxisFeaturiser featuriser({{"big", {0, 0.f}}, {"large", {0, 0.1f}}});
  const GestureDictionary dictionary = entries({"big"});
  const auto matches = match_phrases(dictionary, spoken({"big", "large", "big"}), &featuriser);
  ASSERT_EQ(matches.size(), 3u);  // three runs of one word each
  EXPECT_TRUE(matches[0].said);
  EXPECT_FALSE(matches[1].said);
  EXPECT_TRUE(matches[2].said);
  // A two-word entry: runs (big large) and (large big) share a word; the said one wins.
  GestureDictionary two = entries({"big large"});
  const auto runs = match_phrases(two, spoken({"big", "large", "big"}), &featuriser);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_TRUE(runs[0].said);
  EXPECT_EQ(runs[0].first_word, 0u);
}

// Counts the words it is asked to featurise (each alone).
class CountingFeaturiser : public test::AxisFeaturiser {
 public:
  CountingFeaturiser() : AxisFeaturiser({{"big", {0, 0.f}}, {"large", {0, 0.1f}}}) {}
  TextFeature featurise(const std::vector<std::string>& words) const override {
    this->words += words.size();
    return AxisFeaturiser::featurise(words);
  }
  mutable size_t words = 0;
};

TEST(PhraseMatching, EachDistinctWordIsFeaturisedOnceAndAThresholdOfOneNeedsNoFeatures) {
  // Spoken words and entry phrases are compared by their words' features alone, which
  // word_alone_features keeps for the process (the per-frame word features share them).
  static const CountingFeaturiser featuriser;
  GestureDictionary dictionary = entries({"big", "very big"});
  const auto words = spoken({"a", "large", "house"});
  EXPECT_EQ(match_phrases(dictionary, words, &featuriser).size(), 1u);
  EXPECT_EQ(featuriser.words, 3u + 2u);  // a, large, house; then big, very
  match_phrases(dictionary, words, &featuriser);
  EXPECT_EQ(featuriser.words, 5u);  // every word known
  for (DictionaryEntry& entry : dictionary.entries) entry.threshold = 1.f;
  EXPECT_FALSE(looks_for_similar_phrases(dictionary));
  EXPECT_TRUE(match_phrases(dictionary, spoken({"a", "large", "barn"}), &featuriser).empty());  // "large" is not said "big"
  EXPECT_EQ(featuriser.words, 5u);  // said phrases only: "barn" is never featurised
}

}  // namespace
}  // namespace gesturegen
