// The "minilm" featuriser's rules (core/text/sentence_encoder_featuriser.h) over a stand-in
// encoder whose answers are worked out by hand: a sentence's embedding is its bag of ids,
// normalised; a token's state is the one-hot of its id. So what each rule feeds the encoder,
// and what it makes of the answers, can be read off exactly. The real encoders under these
// rules: tests/unit/model/test_runtime_minilm.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "core/text/frame_alignment.h"
#include "core/text/sentence_encoder_featuriser.h"

using namespace gesturegen;

namespace {

// ids 0–4 special; "gestures" is gest ##ure ##s.
const char* kVocabulary = "[PAD]\n[UNK]\n[CLS]\n[SEP]\n[MASK]\nso\nyou\nsee\nthe\nbig\nidea\ngest\n##ure\n##s\n";

std::shared_ptr<const WordPieceTokenizer> tokenizer_of_length(int max_length) {
  WordPieceSettings settings;
  settings.max_length = max_length;
  return std::make_shared<WordPieceTokenizer>(kVocabulary, settings, "vocab.txt");
}

class BagOfIdsFeaturiser : public SentenceEncoderFeaturiser {
 public:
  BagOfIdsFeaturiser(int64_t batch_size, int max_length) : SentenceEncoderFeaturiser(tokenizer_of_length(max_length), batch_size) {}
  mutable std::vector<WordPieceBatch> passes;  // every batch the encoder was given

 protected:
  std::vector<float> sentence_embeddings(const WordPieceBatch& batch) const override {
    passes.push_back(batch);
    std::vector<float> out(size_t(batch.rows) * kTextFeatureDims, 0.f);
    for (int64_t j = 0; j < batch.rows; ++j) {
      float* row = out.data() + j * kTextFeatureDims;
      for (int64_t t = 0; t < batch.lengths[size_t(j)]; ++t) row[batch.ids[size_t(j * batch.length + t)]] += 1.f;
      double length = 0;
      for (int d = 0; d < kTextFeatureDims; ++d) length += double(row[d]) * row[d];
      for (int d = 0; d < kTextFeatureDims; ++d) row[d] = float(row[d] / std::sqrt(length));
    }
    return out;
  }
  std::vector<float> token_states(const WordPieceBatch& batch) const override {
    passes.push_back(batch);
    std::vector<float> out(size_t(batch.rows * batch.length) * kTextFeatureDims, 0.f);
    for (size_t token = 0; token < batch.ids.size(); ++token) out[token * kTextFeatureDims + size_t(batch.ids[token])] = 1.f;
    return out;
  }
};

// The unit bag of `ids`.
TextFeature bag(const std::vector<int64_t>& ids) {
  TextFeature f{};
  for (int64_t id : ids) f[size_t(id)] += 1.f;
  double length = 0;
  for (float v : f) length += double(v) * v;
  for (float& v : f) v = float(v / std::sqrt(length));
  return f;
}

void expect_near(const TextFeature& a, const TextFeature& b) {
  for (int d = 0; d < kTextFeatureDims; ++d) ASSERT_NEAR(a[size_t(d)], b[size_t(d)], 1e-6) << "dim " << d;
}

}  // namespace

TEST(SentenceEncoderFeaturiser, ASegmentIsTheSentenceOfItsWordsAndSilenceGivesZerosWithoutAPass) {
  const BagOfIdsFeaturiser featuriser(64, 16);
  EXPECT_STREQ(featuriser.name(), "minilm");
  // "so you see": [CLS] so you see [SEP].
  expect_near(featuriser.featurise({kPadToken, "so", "so", "you", "see", kPadToken}), bag({2, 5, 6, 7, 3}));
  EXPECT_EQ(featuriser.passes.size(), 1u);
  for (float v : featuriser.featurise({kPadToken, kPadToken})) EXPECT_EQ(v, 0.f);
  EXPECT_EQ(featuriser.passes.size(), 1u);
}

TEST(SentenceEncoderFeaturiser, EqualSentencesPassOnceAndBatchesGoShortestFirstPaddedWithThePadId) {
  const std::vector<std::vector<std::string>> segments = {
      {"the", "big", "idea"}, {"so"}, {"gestures", "you", "see"}, {"so"}, {}, {"the", "big", "idea"}, {"see"}};
  const BagOfIdsFeaturiser two_at_a_time(2, 16), all_at_once(64, 16);
  const std::vector<TextFeature> features = two_at_a_time.featurise_all(segments);
  const std::vector<TextFeature> together = all_at_once.featurise_all(segments);
  ASSERT_EQ(features.size(), segments.size());
  for (size_t i = 0; i < segments.size(); ++i) expect_near(features[i], together[i]);
  expect_near(features[2], bag({2, 11, 12, 13, 6, 7, 3}));
  EXPECT_EQ(features[3], features[1]);
  for (float v : features[4]) EXPECT_EQ(v, 0.f);
  // Four distinct sentences of 3, 3, 5 and 7 ids: two passes, the short ones first.
  ASSERT_EQ(two_at_a_time.passes.size(), 2u);
  EXPECT_EQ(two_at_a_time.passes[0].lengths, (std::vector<int64_t>{3, 3}));
  EXPECT_EQ(two_at_a_time.passes[1].lengths, (std::vector<int64_t>{5, 7}));
  const WordPieceBatch& second = two_at_a_time.passes[1];
  EXPECT_EQ(second.length, 7);
  EXPECT_EQ(std::vector<int64_t>(second.ids.begin(), second.ids.begin() + 7), (std::vector<int64_t>{2, 8, 9, 10, 3, 0, 0}));
}

TEST(SentenceEncoderFeaturiser, AWordInContextIsItsOwnPiecesPooledAndAWordCutOffGivesZeros) {
  // max_length 7: [CLS], five pieces, [SEP].
  const BagOfIdsFeaturiser featuriser(64, 7);
  const std::vector<TextFeature> words = featuriser.words_in_context({{"so", "gestures", "you", "see"}, {"idea"}});
  ASSERT_EQ(words.size(), 5u);
  expect_near(words[0], bag({5}));
  expect_near(words[1], bag({11, 12, 13}));  // the mean of its three pieces' states, made unit
  expect_near(words[2], bag({6}));
  for (float v : words[3]) EXPECT_EQ(v, 0.f);  // "see": no room left
  expect_near(words[4], bag({10}));
  ASSERT_EQ(featuriser.passes.size(), 1u);
  EXPECT_EQ(featuriser.passes[0].lengths, (std::vector<int64_t>{3, 7}));
}
