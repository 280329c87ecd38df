// Words' features alone (core/text/word_alone_features.h) made in the same featuriser call as a
// generation's unit sentences, and the words a generation hands that call
// (core/runtime/word_features.h, words_featurised_alone): one MiniLM pass where there were two.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "core/runtime/word_features.h"
#include "core/text/frame_alignment.h"
#include "core/text/text_featuriser.h"
#include "core/text/word_alone_features.h"

using namespace gesturegen;

namespace {

// The hashed featuriser's answers, with every featurise_all call's segments written down.
class CallRecordingFeaturiser : public TextFeaturiser {
 public:
  TextFeature featurise(const std::vector<std::string>& words) const override { return hashed_.featurise(words); }
  std::vector<TextFeature> featurise_all(const std::vector<std::vector<std::string>>& segments) const override {
    calls.push_back(segments);
    return TextFeaturiser::featurise_all(segments);
  }
  const char* name() const override { return "call-recording"; }
  mutable std::vector<std::vector<std::vector<std::string>>> calls;

 private:
  HashedTextFeaturiser hashed_;
};

}  // namespace

TEST(WordAloneFeatures, WordsFeaturisedWithTheSegmentsAreKeptAndNotAskedForAgain) {
  // Static: the features are kept per featuriser address for the process (word_alone_features.h).
  static const CallRecordingFeaturiser featuriser;
  const HashedTextFeaturiser hashed;
  const std::vector<std::vector<std::string>> segments = {{"the", "big", "big", "wall"}, {"", "", "no", ""}};
  const std::vector<TextFeature> features =
      featurise_all_with_words_alone(featuriser, segments, {"wall", "big", "", "big"});
  // One call: the segments first, then each distinct non-empty word alone, in sorted order.
  ASSERT_EQ(featuriser.calls.size(), 1u);
  EXPECT_EQ(featuriser.calls[0], (std::vector<std::vector<std::string>>{segments[0], segments[1], {"big"}, {"wall"}}));
  // The segments' features are featurise_all's of the segments alone.
  ASSERT_EQ(features.size(), 2u);
  EXPECT_EQ(features[0], hashed.featurise(segments[0]));
  EXPECT_EQ(features[1], hashed.featurise(segments[1]));
  // The words' features came with it: asking for them alone calls the featuriser no more.
  const std::vector<TextFeature> alone = word_alone_features(featuriser, {"big", "", "wall"});
  EXPECT_EQ(featuriser.calls.size(), 1u);
  EXPECT_EQ(alone[0], hashed.featurise({"big"}));
  EXPECT_EQ(alone[1], TextFeature{});
  EXPECT_EQ(alone[2], hashed.featurise({"wall"}));
  // A later pass featurises only the words not yet known, beside its segments.
  featurise_all_with_words_alone(featuriser, {{"no"}}, {"big", "no"});
  ASSERT_EQ(featuriser.calls.size(), 2u);
  EXPECT_EQ(featuriser.calls[1], (std::vector<std::vector<std::string>>{{"no"}, {"no"}}));
}

TEST(WordAloneFeatures, GenerationHandsThePassEveryWordButPadsAndRecordedVocabularyWords) {
  const std::vector<std::vector<std::string>> frames = {{"", "huge", "huge", kPadToken, "big"}, {"wall", "", "big", "a", ""}};
  // Without recorded vocabulary features every spoken word is featurised alone: distinct, sorted.
  EXPECT_EQ(words_featurised_alone(frames), (std::vector<std::string>{"a", "big", "huge", "wall"}));
  WordRetrieval retrieval{{"wall", "big"}, 0.5, nullptr};
  EXPECT_EQ(words_featurised_alone(frames, retrieval), (std::vector<std::string>{"a", "big", "huge", "wall"}));
  // With them, a vocabulary word takes its recorded row and is not featurised.
  retrieval.vocabulary_features = std::make_shared<const std::vector<TextFeature>>(2, TextFeature{});
  EXPECT_EQ(words_featurised_alone(frames, retrieval), (std::vector<std::string>{"a", "huge"}));
  // Retrieval off (threshold 0): the recorded rows are not read, so every word is featurised.
  retrieval.min_similarity = 0.0;
  EXPECT_EQ(words_featurised_alone(frames, retrieval), (std::vector<std::string>{"a", "big", "huge", "wall"}));
}
