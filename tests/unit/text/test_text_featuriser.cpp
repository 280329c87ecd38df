// The hashed text featuriser: its hash against published FNV-1a values, known vectors worked
// out from the rule in text_featuriser.h, and the properties the memory's queries rely on.
#include <gtest/gtest.h>

#include <cmath>

#include "core/text/fnv1a_hash.h"
#include "core/text/frame_alignment.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {
namespace {

const std::string P = kPadToken;

double dot(const TextFeature& a, const TextFeature& b) {
  double sum = 0;
  for (int d = 0; d < kTextFeatureDims; ++d) sum += double(a[d]) * b[d];
  return sum;
}

TextFeature featurise(const std::vector<std::string>& words) { return HashedTextFeaturiser().featurise(words); }

TEST(Fnv1a64, MatchesThePublishedTestVectors) {
  // From the FNV reference test suite (Noll, "FNV hash" test vectors, FNV-1a 64-bit).
  EXPECT_EQ(fnv1a_64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a_64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a_64("foobar"), 0x85944171f73967e8ull);
}

TEST(HashedTextFeaturiser, OneWordIsOneSignedUnitBucketAtAPinnedPlace) {
  // fnv1a_64("hello") = 0xa430d84680aabd0b: fold 0xa430d846 ^ 0x80aabd0b = 0x249a654d =
  // 614098253, mod 384 = 77; bit 63 is 1, so the sign is −. Pinned so that no platform or
  // refactoring moves features that trained models depend on.
  const TextFeature feature = featurise({"hello", "hello", "hello"});
  for (int d = 0; d < kTextFeatureDims; ++d) EXPECT_EQ(feature[d], d == 77 ? -1.0f : 0.0f) << d;
  EXPECT_EQ(HashedTextFeaturiser::bucket_of("hello").index, 77);
  EXPECT_EQ(HashedTextFeaturiser::bucket_of("hello").sign, -1.0f);
}

TEST(HashedTextFeaturiser, TwoWordsAreTheirUnigramsPlusHalfTheirBigramNormalised) {
  // "hello" → bucket 77 (−), "world" → 45 (+), "hello\xFFworld" → 59 (+) (values from the rule,
  // computed by hand from fnv1a_64). Sum: −1 at 77, +1 at 45, +0.5 at 59; length 1.5.
  const TextFeature feature = featurise({P, "Hello", "Hello", "WORLD", P});
  TextFeature expected{};
  expected[77] = -1.0f / 1.5f;
  expected[45] = 1.0f / 1.5f;
  expected[59] = 0.5f / 1.5f;
  for (int d = 0; d < kTextFeatureDims; ++d) EXPECT_FLOAT_EQ(feature[d], expected[d]) << d;
}

TEST(HashedTextFeaturiser, APauseBreaksTheBigram) {
  const TextFeature feature = featurise({"hello", P, P, "world"});
  EXPECT_FLOAT_EQ(feature[59], 0.0f);
  EXPECT_FLOAT_EQ(feature[77], -1.0f / std::sqrt(2.0f));
  EXPECT_FLOAT_EQ(feature[45], 1.0f / std::sqrt(2.0f));
}

TEST(HashedTextFeaturiser, IsDeterministicAndUnitLength) {
  const std::vector<std::string> words = {"so", "so", "when", "i", "have", P, "time", "caf\xC3\xA9"};
  const TextFeature a = featurise(words);
  const TextFeature b = HashedTextFeaturiser().featurise(words);
  EXPECT_EQ(a, b);
  EXPECT_NEAR(dot(a, a), 1.0, 1e-6);
}

TEST(HashedTextFeaturiser, SameWordsGiveTheSameVectorWhateverTheirFrameCountsAndCase) {
  const TextFeature once = featurise({"the", "cat", "sat", P, "down"});
  const TextFeature stretched = featurise({P, P, "the", "the", "The", "cat", "cat", "cat", "cat", "cat", "sat",
                                           P, P, P, "DOWN", "down", P});
  EXPECT_EQ(once, stretched);
}

TEST(HashedTextFeaturiser, SharingThreeOfFourWordsIsCloserThanSharingNone) {
  const TextFeature a = featurise({"the", "cat", "sat", "down"});
  const TextFeature shares_three = featurise({"the", "cat", "sat", "up"});
  const TextFeature shares_none = featurise({"birds", "fly", "over", "water"});
  const double close = dot(a, shares_three), far = dot(a, shares_none);
  EXPECT_GT(close, far);
  EXPECT_GT(close, 0.5);  // 3 shared unigrams + 2 shared bigrams of 4 + 3 (see the rule)
  EXPECT_LT(std::abs(far), 0.3);
}

TEST(HashedTextFeaturiser, AllPadOrNoFramesGivesZeros) {
  const TextFeature zeros{};
  EXPECT_EQ(featurise(std::vector<std::string>(34, P)), zeros);
  EXPECT_EQ(featurise({}), zeros);
}

}  // namespace
}  // namespace gesturegen
