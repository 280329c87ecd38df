#pragma once
// A Dataset held in memory for model tests: a handful of segments whose poses follow their
// audio (the arm swings with the spectrogram's loudness), so a model can learn them.
// Segment i of a split comes from clip i (clip_names "memory-i"): no two segments share a clip,
// so the dictionary's own-clip rule excludes exactly the reader's own entry.
// With Inputs::full (the baselines' tests) the raw audio is a full 36,267-sample window whose
// 200 Hz tone follows the same loudness, the words say how loud each frame is ("soft", "loud"
// while the envelope is up, pads otherwise), and segments cycle through `speakers` speakers.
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

  struct Inputs {
    bool full = false;   // full-length audio and loudness words
    int speakers = 1;
  };

  // `count` segments per split (train and val share the generator, different phases).
  InMemoryDataset(int count, uint64_t seed = 3) : InMemoryDataset(count, Inputs{}, seed) {}
  InMemoryDataset(int count, Inputs inputs, uint64_t seed = 3) : inputs_(inputs) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    if (inputs_.full) vocabulary_ = {"", "soft", "loud"};
    for (int split = 0; split < 2; ++split)
      for (int s = 0; s < count; ++s) records_[split].push_back(make(rng, u));
    for (int s = 0; s < count; ++s) clips_.push_back("memory-" + std::to_string(s));
  }

  int64_t size(Split split) const override { return split == Split::Test ? 0 : int64_t(records_[int(split)].size()); }
  SegmentView segment(Split split, int64_t index) const override {
    const Record& r = records_[int(split)].at(index);
    return {r.poses.data(), r.log_mel.data(), r.text.data(), r.words.data(), r.audio.data(),
            int32_t(index % inputs_.speakers), int32_t(index), int32_t(index * 10)};
  }
  int audio_samples() const override { return inputs_.full ? kSegmentAudioSamples : 4; }
  const std::vector<std::string>& vocabulary() const override { return vocabulary_; }
  const std::vector<std::string>& clip_names() const override { return clips_; }
  int speaker_count() const override { return inputs_.speakers; }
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
    r.audio.assign(size_t(audio_samples()), 0.f);
    r.words.assign(kSegmentFrames, 0);
    if (inputs_.full) {
      for (size_t i = 0; i < r.audio.size(); ++i) {
        const int frame = std::min(kSegmentFrames - 1, int(i * 15 / 16000));
        r.audio[i] = 0.8f * loud * envelope[frame] * std::sin(2.f * 3.14159265f * 200.f * float(i) / 16000.f);
      }
      for (int f = 0; f < kSegmentFrames; ++f)
        if (envelope[f] > 0.5f) r.words[f] = loud > 0.5f ? 2 : 1;
    }
    return r;
  }

  Inputs inputs_;
  std::vector<Record> records_[2];
  std::vector<std::string> vocabulary_{""}, clips_;
  nlohmann::json manifest_ = nlohmann::json::object();
};

}  // namespace gesturegen::test
