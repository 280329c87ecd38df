// The gesture memory over a dataset (core/train/dataset_gesture_memory.h): entries from the train
// split's words, and tracks that never give a word its own clip's motion, in any epoch.
#include <cmath>

#include <gtest/gtest.h>

#include "core/gesture_memory/gesture_window.h"
#include "core/train/dataset_gesture_memory.h"

namespace gesturegen {
namespace {

// Three training clips of 44 frames, each in two segments (frames 0–33 and 10–43). Each says
// "big" over frames 14–17 and gestures around it: in frames 10–21 its right forearm (bone 5)
// turns 30° · (clip + 1) from straight down, its own angle; every other frame is at rest.
class ThreeClipDataset : public Dataset {
 public:
  ThreeClipDataset() {
    for (int c = 0; c < 3; ++c) {
      clips_.push_back("clip-" + std::to_string(c));
      for (int first : {0, 10}) {
        Segment s;
        s.clip = c, s.first = first;
        s.poses.assign(size_t(kSegmentFrames * ted10::kPoseDims), 0.f);
        s.words.assign(kSegmentFrames, 0);
        for (int f = 0; f < kSegmentFrames; ++f) {
          const int frame = first + f;
          for (int b = 0; b < ted10::kBoneCount; ++b) s.poses[size_t(f * ted10::kPoseDims + 3 * b + 1)] = 1.f;
          if (frame >= 10 && frame < 22) {
            const double angle = angle_of(c) * M_PI / 180.0;
            s.poses[size_t(f * ted10::kPoseDims + 15)] = float(std::sin(angle));
            s.poses[size_t(f * ted10::kPoseDims + 16)] = float(std::cos(angle));
          }
          if (frame >= 14 && frame < 18) s.words[size_t(f)] = 1;
        }
        segments_.push_back(std::move(s));
      }
    }
  }
  static double angle_of(int clip) { return 30.0 * (clip + 1); }

  int64_t size(Split split) const override { return split == Split::Train ? int64_t(segments_.size()) : 0; }
  SegmentView segment(Split, int64_t index) const override {
    const Segment& s = segments_.at(size_t(index));
    return {s.poses.data(), mel_.data(), text_.data(), s.words.data(), audio_.data(), 0, s.clip, s.first};
  }
  int audio_samples() const override { return 4; }
  const std::vector<std::string>& vocabulary() const override { return vocabulary_; }
  const std::vector<std::string>& clip_names() const override { return clips_; }
  int speaker_count() const override { return 1; }
  const nlohmann::json& manifest() const override { return manifest_; }

 private:
  struct Segment {
    std::vector<float> poses;
    std::vector<int32_t> words;
    int32_t clip = 0, first = 0;
  };
  std::vector<Segment> segments_;
  std::vector<float> mel_ = std::vector<float>(size_t(kMels * kSegmentMelFrames), -80.f);
  std::vector<float> text_ = std::vector<float>(size_t(kTextFeatureDims), 0.f);
  std::vector<float> audio_ = std::vector<float>(4, 0.f);
  std::vector<std::string> vocabulary_{"", "big"}, clips_;
  nlohmann::json manifest_ = nlohmann::json::object();
};

// The right forearm's x at `frame` of a track (34 × 28) with the mean pose added back.
float forearm_x(const torch::Tensor& track, int frame) {
  return track[frame][15].item<float>() / track[frame][27].item<float>() + ted10::mean_dir_vec()[5][0];
}

TEST(DatasetGestureMemory, EveryTrainingWordWithAWholeWindowIsAnEntryWeighedByItsGesture) {
  const ThreeClipDataset data;
  const HashedTextFeaturiser featuriser;
  DatasetGestureMemory memory(data, featuriser);
  EXPECT_EQ(memory.use_training_entries(2), 3);
  GestureMemoryConfig config;
  memory.record_names(config);
  EXPECT_EQ(config.words, std::vector<std::string>{"big"});
  EXPECT_EQ(config.clips.size(), 3u);
  GestureMemoryStore store(3);
  memory.store_into(store);
  // Clip c's forearm turns 30° · (c + 1) in 12 of the window's 18 frames, 1 bone of 9: a mean
  // departure of 30 · (c + 1) · 12 / 18 / 9 degrees. Its word retrieves the other two clips'
  // entries, whose windows lie 30° · |c − o| · 12 / 18 / 9 away: clip 0's at 2.22° and 4.44°.
  auto degrees = [](double angle) { return angle * 12 / 18 / 9; };
  auto weight = [&](int c, int o1, int o2) {
    const double distance = (degrees(30.0 * std::abs(c - o1)) + degrees(30.0 * std::abs(c - o2))) / 2;
    return (degrees(30.0 * (c + 1)) / kFullWeightDepartureDeg) * (1 - distance / kConsistentWithinDeg);
  };
  EXPECT_NEAR(store->weight()[0].item<float>(), weight(0, 1, 2), 1e-4);
  EXPECT_NEAR(store->weight()[1].item<float>(), weight(1, 0, 2), 1e-4);
  EXPECT_NEAR(store->weight()[2].item<float>(), weight(2, 0, 1), 1e-4);
  EXPECT_EQ(store->onset()[1].item<int32_t>(), 14);
}

TEST(DatasetGestureMemory, NoWordIsEverGivenItsOwnClipsMotionInAnyEpoch) {
  const ThreeClipDataset data;
  const HashedTextFeaturiser featuriser;
  DatasetGestureMemory memory(data, featuriser);
  memory.use_training_entries(2);
  GestureMemoryStore store(3);
  memory.store_into(store);
  for (int32_t clip = 0; clip < 3; ++clip) {
    ASSERT_EQ(memory.candidates_of(clip, 0).size(), 2u);
    for (const RetrievedEntry& e : memory.candidates_of(clip, 0)) EXPECT_NE(memory.entry_clip(e.entry), clip);
  }
  // Each word's track mixes the other two clips' windows by their weights, whatever the epoch's
  // draws (dropout 0 here, so every epoch places the same entries).
  GestureMemoryConfig config;
  config.dropout = 0, config.segment_dropout = 0;
  auto x_of = [](int clip) { return float(std::sin(ThreeClipDataset::angle_of(clip) * M_PI / 180.0)); };
  for (int epoch = 0; epoch < 5; ++epoch) {
    torch::manual_seed(uint64_t(epoch));
    const torch::Tensor tracks = memory.tracks(Split::Train, {0, 2, 4}, &config);  // each clip's first segment
    for (int32_t clip = 0; clip < 3; ++clip) {
      const int a = (clip + 1) % 3, b = (clip + 2) % 3;
      const float wa = store->weight()[a].item<float>(), wb = store->weight()[b].item<float>();
      EXPECT_NEAR(forearm_x(tracks[clip], 16), (wa * x_of(a) + wb * x_of(b)) / (wa + wb), 1e-4) << "epoch " << epoch;
      EXPECT_NEAR(tracks[clip][16][27].item<float>(), std::max(wa, wb), 1e-6);
    }
  }
  // With one candidate a word follows the nearest other clip's entry: a tie, so the lowest.
  memory.use_training_entries(1);
  EXPECT_NEAR(forearm_x(memory.tracks(Split::Train, {2}, nullptr)[0], 16), x_of(0), 1e-4);
  EXPECT_NEAR(forearm_x(memory.tracks(Split::Train, {0}, nullptr)[0], 16), x_of(1), 1e-4);
}

TEST(DatasetGestureMemory, DroppedWordsAndSegmentsGetNoTrack) {
  const ThreeClipDataset data;
  const HashedTextFeaturiser featuriser;
  DatasetGestureMemory memory(data, featuriser);
  memory.use_training_entries(2);
  GestureMemoryConfig config;
  config.dropout = 1.0;
  EXPECT_EQ(memory.tracks(Split::Train, {0, 2}, &config).abs().sum().item<float>(), 0.f);
  config.dropout = 0, config.segment_dropout = 1.0;
  EXPECT_EQ(memory.tracks(Split::Train, {0, 2}, &config).abs().sum().item<float>(), 0.f);
}

}  // namespace
}  // namespace gesturegen
