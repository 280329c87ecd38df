// Per-frame word features (core/model_inputs/frame_word_features.h, generator.word_feature_dims):
// each frame gets its own word's feature, pads get zeros, and the decoder reading them places a
// word's effect at that word's frames — a change of one frame's word moves only the outputs
// within the decoder's receptive field (3 convolutions of width 3: ±3 frames), which is what
// lets a model say WHEN a gesture's word is spoken.
#include <gtest/gtest.h>

#include <cmath>

#include "core/model/gesture_network.h"
#include "core/model_inputs/frame_word_features.h"
#include "core/text/text_featuriser.h"
#include "test_support/model_inputs.h"
#include "test_support/test_paths.h"

using namespace gesturegen;

TEST(FrameWordFeatures, EachFrameHoldsItsOwnWordsFeatureAndPadsAreZero) {
  const HashedTextFeaturiser hashed;
  const std::vector<std::vector<std::string>> words = {{"", "big", "big", "", "you"}, {"no", "", "", "", ""}};
  const torch::Tensor f = frame_word_features(hashed, words);
  ASSERT_EQ(f.sizes(), (std::vector<int64_t>{2, 5, kTextFeatureDims}));
  auto expected = [&](const std::string& word) {
    const TextFeature t = hashed.featurise({word});
    return torch::from_blob(const_cast<float*>(t.data()), {kTextFeatureDims}).clone();
  };
  EXPECT_TRUE(torch::equal(f[0][1], expected("big")));
  EXPECT_TRUE(torch::equal(f[0][2], expected("big")));
  EXPECT_TRUE(torch::equal(f[0][4], expected("you")));
  EXPECT_TRUE(torch::equal(f[1][0], expected("no")));
  EXPECT_FALSE(torch::equal(f[0][1], f[0][4]));
  for (auto [b, t] : {std::pair{0, 0}, {0, 3}, {1, 1}, {1, 4}}) EXPECT_EQ(f[b][t].abs().sum().item<float>(), 0.f);
  // A word's feature is unit length (the featuriser's L2 normalisation).
  EXPECT_NEAR(f[0][1].norm().item<float>(), 1.f, 1e-5);
}

namespace {
// Features chosen by hand: "big" and "small" are axes, "gigantic" has cosine 0.9 with "big",
// "zebra" cosine 0.3 with it, "tiny" is "small" itself seen from another word.
class HandMadeFeaturiser : public TextFeaturiser {
 public:
  TextFeature featurise(const std::vector<std::string>& words) const override {
    TextFeature f{};
    const std::string& w = words.at(0);
    if (w == "big") f[0] = 1.f;
    if (w == "small" || w == "tiny") f[1] = 1.f;
    if (w == "gigantic") { f[0] = 0.9f; f[2] = std::sqrt(1.f - 0.81f); }
    if (w == "zebra") { f[0] = 0.3f; f[3] = std::sqrt(1.f - 0.09f); }
    return f;
  }
  const char* name() const override { return "hand-made"; }
};
}  // namespace

TEST(FrameWordFeatures, AnUnknownWordRetrievesTheMostSimilarKnownWordAboveTheThreshold) {
  const HandMadeFeaturiser featuriser;
  const std::vector<std::vector<std::string>> words = {{"gigantic", "zebra", "big", "", "small"}};
  const WordRetrieval retrieval{{"small", "big"}, 0.5};
  const torch::Tensor plain = frame_word_features(featuriser, words);
  const torch::Tensor retrieved = frame_word_features(featuriser, words, retrieval);
  // "gigantic" (cosine 0.9 with "big", 0 with "small") is gestured exactly like "big".
  EXPECT_TRUE(torch::equal(retrieved[0][0], plain[0][2]));
  EXPECT_FALSE(torch::equal(plain[0][0], plain[0][2]));
  // "zebra" is nearest to "big" too, but at 0.3 < 0.5 it keeps its own feature.
  EXPECT_TRUE(torch::equal(retrieved[0][1], plain[0][1]));
  // Known words and pads are untouched.
  for (int t : {2, 3, 4}) EXPECT_TRUE(torch::equal(retrieved[0][t], plain[0][t])) << "frame " << t;
  // A lower threshold lets "zebra" retrieve "big"; retrieval off (no vocabulary) changes nothing.
  EXPECT_TRUE(torch::equal(frame_word_features(featuriser, words, {{"small", "big"}, 0.25})[0][1], plain[0][2]));
  EXPECT_TRUE(torch::equal(frame_word_features(featuriser, words, {{}, 0.5}), plain));
}

TEST(FrameWordFeatures, EachRetrievalRuleKeepsItsOwnAnswersFromCallToCall) {
  // The features are kept per featuriser and rule for the process: asking again gives the same
  // tensor, and another vocabulary is not answered from the first one's choices.
  const HandMadeFeaturiser featuriser;
  const std::vector<std::vector<std::string>> words = {{"gigantic", "big"}, {"small", "gigantic"}};
  const torch::Tensor first = frame_word_features(featuriser, words, {{"small", "big"}, 0.5});
  EXPECT_TRUE(torch::equal(frame_word_features(featuriser, words, {{"small", "big"}, 0.5}), first));
  EXPECT_TRUE(torch::equal(first[1][1], first[0][1]));  // "gigantic" → "big" in both segments
  // With "small" alone known, "gigantic" (cosine 0 with it) keeps its own feature.
  const torch::Tensor small_only = frame_word_features(featuriser, words, {{"small"}, 0.5});
  EXPECT_TRUE(torch::equal(small_only[0][0], frame_word_features(featuriser, {{"gigantic"}})[0][0]));
  EXPECT_FALSE(torch::equal(small_only[0][0], first[0][0]));
}

namespace {
// HandMadeFeaturiser that writes down each word it is asked to featurise.
class CountingFeaturiser : public HandMadeFeaturiser {
 public:
  TextFeature featurise(const std::vector<std::string>& words) const override {
    asked.push_back(words.at(0));
    return HandMadeFeaturiser::featurise(words);
  }
  mutable std::vector<std::string> asked;
};
}  // namespace

TEST(FrameWordFeatures, TheVocabularyIsFeaturisedOnlyWhenAWordOutsideItComes) {
  // Generation of known words (or none) must not pay for featurising every vocabulary word; the
  // first unknown word makes the table featurise the vocabulary, once, and a word featurised
  // before is not featurised again (word_alone_features keeps it). Static: its own address, so
  // no earlier test's featuriser has answered for it (core/text/word_alone_features.h).
  static const CountingFeaturiser featuriser;
  const WordRetrieval retrieval{{"small", "big", "tiny"}, 0.5};
  frame_word_features(featuriser, {{"", "big", ""}}, retrieval);
  EXPECT_EQ(featuriser.asked, (std::vector<std::string>{"big"}));
  featuriser.asked.clear();
  const torch::Tensor unknown = frame_word_features(featuriser, {{"gigantic"}}, retrieval);
  EXPECT_EQ(featuriser.asked, (std::vector<std::string>{"small", "tiny", "gigantic"}));
  EXPECT_TRUE(torch::equal(unknown[0][0], frame_word_features(featuriser, {{"big"}}, retrieval)[0][0]));
  featuriser.asked.clear();
  frame_word_features(featuriser, {{"zebra"}}, retrieval);
  EXPECT_EQ(featuriser.asked, (std::vector<std::string>{"zebra"}));
}

TEST(FrameWordFeatures, AWordMovesTheOutputOnlyNearItsOwnFrames) {
  ModelConfig c = read_model_config(test::source_dir() / "assets" / "configs" / "tiny.json");
  c.generator.word_feature_dims = 8;
  GestureNetwork net(c);
  net->eval();
  ASSERT_TRUE(net->generator()->word_encoder());
  torch::NoGradGuard no_grad;
  SegmentInputs in = test::segment_inputs(1, torch::rand({1, 128, 70}) * -80.0, torch::randn({1, 384}));
  const HashedTextFeaturiser hashed;
  std::vector<std::vector<std::string>> words(1, std::vector<std::string>(kSegmentFrames));
  in.word_features = frame_word_features(hashed, words);
  const torch::Tensor silent = net->generate(in).poses;
  // Undefined word features read as zeros: the same as a segment without words.
  SegmentInputs unset = in;
  unset.word_features = torch::Tensor();
  EXPECT_TRUE(torch::allclose(net->generate(unset).poses, silent));
  words[0][20] = "big";
  in.word_features = frame_word_features(hashed, words);
  const torch::Tensor spoken = net->generate(in).poses;
  const torch::Tensor change = (spoken - silent).abs().sum(2)[0];  // per frame
  for (int t = 0; t < kSegmentFrames; ++t) {
    if (t >= 17 && t <= 23) continue;
    EXPECT_EQ(change[t].item<float>(), 0.f) << "frame " << t;
  }
  EXPECT_GT(change[20].item<float>(), 0.f);
}

TEST(FrameWordFeatures, RecordedVocabularyFeaturesStandInForFeaturisingTheVocabulary) {
  // A model file records its vocabulary's features (inference.word_vocabulary_features): an
  // unknown word is compared with those, the featuriser is asked for the spoken word alone, and
  // the word takes the recorded row it retrieves; a vocabulary word takes its own row. Here the rows are swapped on purpose ("small"
  // recorded with "big"'s feature), so following the recorded rows is visible.
  static const CountingFeaturiser featuriser;
  WordRetrieval retrieval{{"small", "big"}, 0.5, nullptr};
  TextFeature big_axis{}, small_axis{};
  big_axis[0] = 1.f;
  small_axis[1] = 1.f;
  retrieval.vocabulary_features = std::make_shared<const std::vector<TextFeature>>(std::vector<TextFeature>{big_axis, small_axis});
  const torch::Tensor f = frame_word_features(featuriser, {{"gigantic"}}, retrieval);
  EXPECT_EQ(featuriser.asked, (std::vector<std::string>{"gigantic"}));
  // "gigantic" is 0.9 from the row recorded for "small" and takes that row.
  EXPECT_EQ(f[0][0][0].item<float>(), 1.f);
  EXPECT_EQ(f[0][0].abs().sum().item<float>(), 1.f);
  // A vocabulary word takes its own recorded row without being featurised.
  const torch::Tensor known = frame_word_features(featuriser, {{"big", "small"}}, retrieval);
  EXPECT_EQ(featuriser.asked, (std::vector<std::string>{"gigantic"}));
  EXPECT_EQ(known[0][0][1].item<float>(), 1.f);  // "big" recorded with "small"'s axis
  EXPECT_EQ(known[0][1][0].item<float>(), 1.f);
}
