// TextFeaturedDataset: each segment's text feature is the given featuriser's of that segment's
// own per-frame words, computed in one batch per split; everything else is the base dataset's.
#include <gtest/gtest.h>

#include <sstream>

#include "core/data/text_featured_dataset.h"
#include "core/text/segment_sentence.h"

namespace gesturegen {
namespace {

// Segments whose frames say given words (ids into a small vocabulary).
class WordsDataset : public Dataset {
 public:
  explicit WordsDataset(std::vector<std::vector<int32_t>> train) {
    for (auto& words : train) {
      words.resize(kSegmentFrames, 0);
      words_.push_back(words);
      hashed_.push_back(std::vector<float>(kTextFeatureDims, -1.f));  // what the dataset stores
    }
  }
  int64_t size(Split split) const override { return split == Split::Train ? int64_t(words_.size()) : 0; }
  SegmentView segment(Split, int64_t i) const override {
    return {poses_.data(), nullptr, hashed_[size_t(i)].data(), words_[size_t(i)].data(), nullptr, 0, 7, int32_t(10 * i)};
  }
  int audio_samples() const override { return 0; }
  const std::vector<std::string>& vocabulary() const override { return vocabulary_; }
  const std::vector<std::string>& clip_names() const override { return clips_; }
  int speaker_count() const override { return 1; }
  const nlohmann::json& manifest() const override { return manifest_; }

 private:
  std::vector<std::vector<int32_t>> words_;
  std::vector<std::vector<float>> hashed_;
  std::vector<float> poses_ = std::vector<float>(kSegmentFrames * 27, 0.f);
  std::vector<std::string> vocabulary_{"", "big", "idea", "tiny"}, clips_{"c"};
  nlohmann::json manifest_ = {{"text_featuriser", "hashed"}};
};

// Dimension 0: the number of words of the segment's sentence; dimension 1 + k: 1 when the
// sentence holds vocabulary word k. Counts how often it is asked and for how many segments.
class CountingFeaturiser : public TextFeaturiser {
 public:
  TextFeature featurise(const std::vector<std::string>& words) const override {
    TextFeature f{};
    const std::string sentence = segment_sentence(words);
    std::istringstream in(sentence);
    for (std::string w; in >> w;) {
      f[0] += 1;
      f[w == "big" ? 1 : w == "idea" ? 2 : 3] = 1;
    }
    return f;
  }
  std::vector<TextFeature> featurise_all(const std::vector<std::vector<std::string>>& segments) const override {
    ++calls;
    segments_seen += int(segments.size());
    return TextFeaturiser::featurise_all(segments);
  }
  const char* name() const override { return "counting"; }
  mutable int calls = 0, segments_seen = 0;
};

TEST(TextFeaturedDataset, EachSegmentGetsTheFeatureOfItsOwnWordsComputedInOneBatch) {
  const WordsDataset base({{0, 1, 1, 2, 0}, {3, 3, 0, 3}, {}});
  const CountingFeaturiser featuriser;
  std::ostringstream progress;
  const TextFeaturedDataset data(base, featuriser, &progress);
  EXPECT_EQ(featuriser.calls, 3);  // one batch per split (val and test are empty)
  EXPECT_EQ(featuriser.segments_seen, 3);
  ASSERT_EQ(data.size(Split::Train), 3);
  const SegmentView a = data.segment(Split::Train, 0), b = data.segment(Split::Train, 1), c = data.segment(Split::Train, 2);
  EXPECT_EQ(a.text_feature[0], 2.f);  // "big idea"
  EXPECT_EQ(a.text_feature[1], 1.f);
  EXPECT_EQ(a.text_feature[2], 1.f);
  EXPECT_EQ(b.text_feature[0], 2.f);  // "tiny tiny": a pause between the frames
  EXPECT_EQ(b.text_feature[3], 1.f);
  EXPECT_EQ(c.text_feature[0], 0.f);  // silence
  // Everything but the text feature is the base dataset's, in place.
  EXPECT_EQ(a.poses, base.segment(Split::Train, 0).poses);
  EXPECT_EQ(a.word_ids, base.segment(Split::Train, 0).word_ids);
  EXPECT_EQ(b.first_frame, 10);
  EXPECT_EQ(data.manifest()["text_featuriser"], "counting");
  EXPECT_NE(progress.str().find("3 segments"), std::string::npos) << progress.str();
}

TEST(TextFeaturedDataset, SegmentFrameWordsReadTheVocabulary) {
  const WordsDataset base({{0, 2, 2, 0, 1}});
  const auto words = segment_frame_words(base, base.segment(Split::Train, 0));
  ASSERT_EQ(words.size(), size_t(kSegmentFrames));
  EXPECT_EQ(words[0], "");
  EXPECT_EQ(words[1], "idea");
  EXPECT_EQ(words[4], "big");
  EXPECT_EQ(words[33], "");
}

}  // namespace
}  // namespace gesturegen
