#pragma once
// A Dataset held in memory for model tests: a handful of segments whose poses follow their
// audio (the arm swings with the spectrogram's loudness), so a model can learn them.
#include <cmath>
#include <random>

#include "core/data/dataset.h"
#include "core/skeleton/ted10.h"
#include "core/text/text_featuriser.h"

namespace gesturegen::test {

class InMemoryDataset : public Dataset {
 public:
  struct Record {
    std::vector<float> poses, log_mel, text, audio;
    std::vector<int32_t> words;
  };

  // `count` segments per split (train and val share the generator, different phases).
  InMemoryDataset(int count, uint64_t seed = 3) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (int split = 0; split < 2; ++split)
      for (int s = 0; s < count; ++s) records_[split].push_back(make(rng, u));
  }

  int64_t size(Split split) const override { return split == Split::Test ? 0 : int64_t(records_[int(split)].size()); }
  SegmentView segment(Split split, int64_t index) const override {
    const Record& r = records_[int(split)].at(index);
    return {r.poses.data(), r.log_mel.data(), r.text.data(), r.words.data(), r.audio.data(), 0, 0, int32_t(index * 10)};
  }
  int audio_samples() const override { return 4; }
  const std::vector<std::string>& vocabulary() const override { return vocabulary_; }
  const std::vector<std::string>& clip_names() const override { return clips_; }
  int speaker_count() const override { return 1; }
  const nlohmann::json& manifest() const override { return manifest_; }

 private:
  Record make(std::mt19937& rng, std::uniform_real_distribution<float>& u) {
    Record r;
    const float rate = 0.2f + 0.6f * u(rng), phase = 6.28f * u(rng), loud = u(rng);
    r.log_mel.resize(kMels * kSegmentMelFrames);
    std::vector<float> envelope(kSegmentFrames);
    for (int f = 0; f < kSegmentFrames; ++f) envelope[f] = 0.5f + 0.5f * std::sin(rate * f + phase);
    for (int m = 0; m < kMels; ++m)
      for (int t = 0; t < kSegmentMelFrames; ++t)
        r.log_mel[m * kSegmentMelFrames + t] = -80.f + 70.f * loud * envelope[std::min(kSegmentFrames - 1, t * kSegmentFrames / kSegmentMelFrames)] * (m < 64 ? 1.f : 0.5f);
    r.poses.resize(kSegmentFrames * ted10::kPoseDims);
    const auto& mean = ted10::mean_dir_vec();
    for (int f = 0; f < kSegmentFrames; ++f)
      for (int b = 0; b < ted10::kBoneCount; ++b) {
        Eigen::Vector3f v = mean[b];
        if (b >= 4) v += Eigen::Vector3f(0.6f * loud * envelope[f] * (b < 7 ? 1.f : -1.f), 0.3f * loud * envelope[f], 0.f);
        v.normalize();
        for (int c = 0; c < 3; ++c) r.poses[f * ted10::kPoseDims + 3 * b + c] = v[c];
      }
    r.text.assign(kTextFeatureDims, 0.f);
    r.text[int(loud * 10) % kTextFeatureDims] = 1.f;
    r.audio.assign(4, 0.f);
    r.words.assign(kSegmentFrames, 0);
    return r;
  }

  std::vector<Record> records_[2];
  std::vector<std::string> vocabulary_{""}, clips_{"memory"};
  nlohmann::json manifest_ = nlohmann::json::object();
};

}  // namespace gesturegen::test
