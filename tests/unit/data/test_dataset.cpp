// Dataset build and reading: segment counts, each TED filter on a crafted clip, the round trip
// (what is built is what is read), determinism, split by clip, and bad sources.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iterator>
#include <set>

#include "core/audio/audio_io.h"
#include "core/audio/log_mel.h"
#include "core/common/input_error.h"
#include "core/data/clip.h"
#include "core/data/dataset.h"
#include "core/data/dataset_build.h"
#include "core/data/dataset_sources.h"
#include "core/data/segment_filters.h"
#include "core/data/synthetic_corpus.h"
#include "core/text/frame_alignment.h"
#include "core/text/text_featuriser.h"
#include "core/text/transcript_io.h"
#include "test_support/input_error_of.h"
#include "test_support/test_paths.h"
#include "test_support/bvh_fixture.h"

namespace gesturegen {
namespace {

namespace fs = std::filesystem;

TEST(DatasetSegments, CountIsFloorOfLengthMinus34Over10PlusOne) {
  for (int n : {0, 33, 34, 35, 43, 44, 100, 1234}) {
    const int expected = n < 34 ? 0 : (n - 34) / 10 + 1;
    EXPECT_EQ(segment_count(n), expected) << n;
    if (expected > 0) EXPECT_LE(10 * (expected - 1) + 34, n);       // the last segment fits
    if (expected > 0) EXPECT_GT(10 * expected + 34, n);             // and one more would not
  }
  EXPECT_EQ(segment_count(100), 7);
}

// A clip of the mean pose with both forearms swinging (passes every filter).
PoseSequence moving_clip(int frames, double swing = 0.6) {
  PoseSequence poses(frames, ted10::kPoseDims);
  for (int f = 0; f < frames; ++f) {
    for (int b = 0; b < ted10::kBoneCount; ++b) bone_vector(poses, f, b) = ted10::mean_dir_vec()[b].normalized();
    const float a = static_cast<float>(swing * std::sin(f * 0.5));
    bone_vector(poses, f, 5) = Eigen::Vector3f(std::sin(a), 0.2f, std::cos(a)).normalized();
    bone_vector(poses, f, 8) = Eigen::Vector3f(-std::sin(a), 0.2f, std::cos(a)).normalized();
  }
  return poses;
}

Transcript words_every(double step, double until) {
  Transcript t;
  int i = 0;
  for (double s = 0.05; s + step <= until; s += step) t.push_back({"w" + std::to_string(i++ % 7), s, s + step * 0.8});
  return t;
}

void set_spine_tilt(PoseSequence& poses, int frame, double degrees) {
  const double r = degrees * M_PI / 180;
  bone_vector(poses, frame, 0) = Eigen::Vector3f(0, -std::cos(r), std::sin(r));
}

TEST(DatasetFilters, EachFilterDropsItsCraftedClip) {
  const Transcript talk = words_every(0.3, 10);
  PoseSequence good = moving_clip(34);
  EXPECT_EQ(judge_segment(good, 0, talk), SegmentVerdict::Kept);

  EXPECT_EQ(judge_segment(good, 0, {{"one", 0.5, 0.9}}), SegmentVerdict::TooFewWords);
  EXPECT_EQ(judge_segment(good, 0, {{"one", 0.5, 0.9}, {"two", 1.0, 1.2}}), SegmentVerdict::Kept);
  EXPECT_EQ(judge_segment(good, 0, {{"late", 2.3, 2.5}, {"later", 2.6, 2.9}}), SegmentVerdict::TooFewWords);  // after 34/15 s

  EXPECT_EQ(judge_segment(moving_clip(34, 0.0), 0, talk), SegmentVerdict::Static);
  EXPECT_EQ(judge_segment(moving_clip(34, 0.02), 0, talk), SegmentVerdict::Static);

  PoseSequence one_bad_frame = good;
  set_spine_tilt(one_bad_frame, 17, 35);  // worst frame beyond 30°
  EXPECT_EQ(judge_segment(one_bad_frame, 0, talk), SegmentVerdict::SpineTilted);
  PoseSequence leaning = good, slightly = good;
  for (int f = 0; f < 34; ++f) set_spine_tilt(leaning, f, 25), set_spine_tilt(slightly, f, 15);  // mean beyond 20°, worst < 30°
  EXPECT_EQ(judge_segment(leaning, 0, talk), SegmentVerdict::SpineTilted);
  EXPECT_EQ(judge_segment(slightly, 0, talk), SegmentVerdict::Kept);

  // Frozen wrists: only the head nods (enough motion for the static filter).
  PoseSequence nodding = moving_clip(34, 0.0);
  for (int f = 0; f < 34; ++f) {
    const float a = 0.9f * std::sin(f * 0.6f);
    bone_vector(nodding, f, 1) = Eigen::Vector3f(0, -std::cos(a), std::sin(a));
    bone_vector(nodding, f, 2) = Eigen::Vector3f(std::sin(a), -std::cos(a), 0);
  }
  EXPECT_EQ(judge_segment(nodding, 0, talk), SegmentVerdict::WristsFrozen);
}

// A TED-export-style source folder written by the test: per clip a WAV, a transcript JSON and
// a clip JSON, plus ted_export.json naming the speakers.
struct Fixture {
  fs::path folder;
  std::vector<std::string> names;
  std::vector<int> frames;
};

MonoAudio tone(int samples, double hz) {
  MonoAudio audio;
  audio.samples.resize(samples);
  for (int i = 0; i < samples; ++i) audio.samples[i] = static_cast<float>(0.3 * std::sin(2 * M_PI * hz * i / 16000.0) * (0.6 + 0.4 * std::sin(i / 3000.0)));
  return audio;
}

Fixture write_ted_export(const std::string& name, int clips) {
  Fixture fx;
  fx.folder = test::scratch_dir(name);
  nlohmann::json index = {{"format", "gesturegen-ted-export"}, {"version", 1}, {"clips", nlohmann::json::array()}};
  for (int c = 0; c < clips; ++c) {
    const std::string stem = "vid" + std::to_string(c % 3) + "_clip" + std::to_string(c);
    const int frames = 60 + 17 * c;  // 60 → 3 segments, 77 → 5, 94 → 7 …
    const double seconds = frames / 15.0;
    write_wav(fx.folder / (stem + ".wav"), tone(static_cast<int>(std::lround(seconds * 16000)), 180 + 40 * c));
    const Transcript words = words_every(0.35, seconds);
    write_transcript_json(fx.folder / (stem + ".json"), words);
    Clip clip;
    clip.dir_vecs = moving_clip(frames, 0.5 + 0.02 * c);
    write_clip(fx.folder / (stem + ".clip.json"), clip);
    index["clips"].push_back({{"name", stem}, {"speaker", "vid" + std::to_string(c % 3)}});
    fx.names.push_back(stem);
    fx.frames.push_back(frames);
  }
  std::ofstream(fx.folder / "ted_export.json") << index.dump();
  return fx;
}

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(DatasetBuild, WhatIsBuiltIsWhatIsRead) {
  const Fixture fx = write_ted_export("dataset-roundtrip-src", 6);
  const fs::path out = test::scratch_dir("dataset-roundtrip") / "ds";
  DatasetBuildOptions options;
  options.source = fx.folder;
  options.out = out;
  options.val_fraction = 0.2;
  options.test_fraction = 0.2;
  const nlohmann::json manifest = build_dataset(options);
  EXPECT_EQ(manifest["source"]["format"], "ted-export");
  const auto dataset = Dataset::open(out);
  EXPECT_EQ(dataset->audio_samples(), 36267);
  EXPECT_EQ(dataset->speaker_count(), 3);
  EXPECT_EQ(dataset->clip_names().size(), 6u);
  int64_t expected_segments = 0;
  for (int n : fx.frames) expected_segments += segment_count(n);
  EXPECT_EQ(dataset->size(Split::Train) + dataset->size(Split::Val) + dataset->size(Split::Test), expected_segments);
  EXPECT_EQ(manifest["filters"]["kept"].get<int64_t>(), expected_segments);
  EXPECT_GT(dataset->size(Split::Val), 0);
  EXPECT_GT(dataset->size(Split::Test), 0);

  const HashedTextFeaturiser featuriser;
  std::map<int, Split> split_of_clip;
  for (Split split : {Split::Train, Split::Val, Split::Test})
    for (int64_t i = 0; i < dataset->size(split); ++i) {
      const SegmentView view = dataset->segment(split, i);
      // Split by clip: a clip's segments are all in one split.
      const auto [it, inserted] = split_of_clip.emplace(view.clip, split);
      EXPECT_EQ(it->second, split) << "clip " << view.clip << " in two splits";
      const std::string name = dataset->clip_names()[view.clip];
      const fs::path stem = fx.folder / name;
      const Clip clip = read_clip(stem.string() + ".clip.json");
      const MonoAudio audio = load_audio(stem.string() + ".wav");
      const Transcript words = read_transcript(stem.string() + ".json").words;
      ASSERT_LE(view.first_frame + 34, clip.frame_count());
      EXPECT_EQ(view.first_frame % 10, 0);
      for (int k = 0; k < 34 * 27; ++k) ASSERT_EQ(view.poses[k], clip.dir_vecs(view.first_frame + k / 27, k % 27));
      const auto frame_words = words_per_frame(words, static_cast<int>(clip.frame_count()));
      std::vector<std::string> segment_words;
      for (int f = 0; f < 34; ++f) {
        const std::string& w = frame_words[view.first_frame + f];
        segment_words.push_back(w);
        ASSERT_EQ(view.word_ids[f] == 0, w == kPadToken);
        if (view.word_ids[f] != 0) ASSERT_EQ(dataset->vocabulary()[view.word_ids[f]], w);
      }
      const TextFeature feature = featuriser.featurise(segment_words);
      for (int d = 0; d < kTextFeatureDims; ++d) ASSERT_EQ(view.text_feature[d], feature[d]);
      const LogMelSpectrogram mel = log_mel_frames_for_segment(log_mel(audio.samples), view.first_frame,
                                                               static_cast<int>(clip.frame_count()));
      ASSERT_EQ(mel.values.size(), size_t(128 * 70));
      for (size_t k = 0; k < mel.values.size(); ++k) ASSERT_EQ(view.log_mel[k], mel.values[k]);
      const int64_t first_sample = std::llround(view.first_frame * 16000.0 / 15.0);
      for (int k = 0; k < dataset->audio_samples(); ++k) {
        const float expected = first_sample + k < static_cast<int64_t>(audio.samples.size()) ? audio.samples[first_sample + k] : 0.0f;
        ASSERT_EQ(view.audio[k], expected) << k;
      }
      EXPECT_EQ(dataset->manifest()["speakers"][view.speaker], name.substr(0, 4));
    }
  EXPECT_EQ(split_of_clip.size(), 6u);
  EXPECT_THROW(dataset->segment(Split::Train, dataset->size(Split::Train)), std::out_of_range);
}

TEST(DatasetBuild, SameSourceAndSeedGiveIdenticalArraysAndAnotherSeedAnotherSplit) {
  const Fixture fx = write_ted_export("dataset-determinism-src", 8);
  const fs::path root = test::scratch_dir("dataset-determinism");
  DatasetBuildOptions options;
  options.source = fx.folder;
  options.val_fraction = 0.25;
  options.test_fraction = 0.25;
  options.out = root / "a";
  build_dataset(options);
  options.out = root / "b";
  build_dataset(options);
  for (const auto& entry : fs::directory_iterator(root / "a"))
    EXPECT_EQ(bytes_of(entry.path()), bytes_of(root / "b" / entry.path().filename())) << entry.path().filename();
  std::set<std::string> splits_by_seed;
  for (uint64_t seed = 2; seed < 6; ++seed) {
    options.seed = seed;
    options.out = root / "c";
    splits_by_seed.insert(build_dataset(options)["clips"].dump());
  }
  EXPECT_GT(splits_by_seed.size(), 1u);
}

std::string build_error(const fs::path& source, const fs::path& out) {
  DatasetBuildOptions options;
  options.source = source;
  options.out = out;
  try {
    build_dataset(options);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

TEST(DatasetBuild, BadSourcesGetClearErrorsAndLeaveTheOldDatasetAlone) {
  const Fixture fx = write_ted_export("dataset-bad-src", 3);
  const fs::path root = test::scratch_dir("dataset-bad");
  DatasetBuildOptions options;
  options.source = fx.folder;
  options.out = root / "ds";
  build_dataset(options);
  const std::string manifest_before = bytes_of(root / "ds" / "manifest.json");

  // A WAV without a transcript.
  write_wav(fx.folder / "stray.wav", tone(16000, 200));
  std::string message = build_error(fx.folder, root / "ds");
  EXPECT_NE(message.find("stray.wav"), std::string::npos) << message;
  EXPECT_NE(message.find("transcript"), std::string::npos) << message;
  fs::remove(fx.folder / "stray.wav");

  // Motion and audio of different lengths.
  write_wav(fx.folder / (fx.names[1] + ".wav"), tone(16000 * 12, 200));
  message = build_error(fx.folder, root / "ds");
  EXPECT_NE(message.find(fx.names[1] + ".clip.json"), std::string::npos) << message;
  EXPECT_NE(message.find("same length"), std::string::npos) << message;

  // The earlier dataset is untouched and no partial folder is left behind.
  EXPECT_EQ(bytes_of(root / "ds" / "manifest.json"), manifest_before);
  for (const auto& entry : fs::directory_iterator(root))
    EXPECT_EQ(entry.path().filename(), "ds") << "left behind: " << entry.path();

  EXPECT_NE(build_error(root / "no-such-folder", root / "x").find("no-such-folder"), std::string::npos);
}

TEST(DatasetBuild, InterruptionLeavesNothing) {
  const Fixture fx = write_ted_export("dataset-interrupt-src", 3);
  const fs::path root = test::scratch_dir("dataset-interrupt");
  DatasetBuildOptions options;
  options.source = fx.folder;
  options.out = root / "ds";
  int polls = 0;
  options.interrupted = [&] { return ++polls > 1; };
  EXPECT_THROW(build_dataset(options), BuildInterrupted);
  EXPECT_TRUE(fs::is_empty(root));
}

TEST(DatasetReader, TruncatedArrayOrMissingManifestIsAnInputError) {
  const Fixture fx = write_ted_export("dataset-reader-src", 2);
  const fs::path root = test::scratch_dir("dataset-reader");
  DatasetBuildOptions options;
  options.source = fx.folder;
  options.out = root / "ds";
  build_dataset(options);
  fs::resize_file(root / "ds" / "poses.f32", fs::file_size(root / "ds" / "poses.f32") - 4);
  try {
    Dataset::open(root / "ds");
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("poses.f32"), std::string::npos) << error.what();
  }
  EXPECT_THROW(Dataset::open(root), InputError);
}

TEST(DatasetReader, AnUnknownKeyInTheManifestIsRefusedNamingTheFileAndTheKey) {
  const Fixture fx = write_ted_export("dataset-keys-src", 2);
  const fs::path root = test::scratch_dir("dataset-keys");
  DatasetBuildOptions options;
  options.source = fx.folder;
  options.out = root / "ds";
  const nlohmann::json built = build_dataset(options);
  const fs::path manifest_path = root / "ds" / "manifest.json";
  EXPECT_NO_THROW(Dataset::open(root / "ds"));  // every key the builder writes
  const std::string manifest = manifest_path.string();
  const std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>> edits = {
      {[](nlohmann::json& m) { m["segmnets"] = 3; }, "segmnets"},
      {[](nlohmann::json& m) { m["splits"]["val"]["frist"] = 0; }, "splits.val.frist"},
      {[](nlohmann::json& m) { m["splits"]["dev"] = m["splits"]["val"]; }, "splits.dev"},
      {[](nlohmann::json& m) { m["arrays"]["poses"]["dtpye"] = "float32"; }, "arrays.poses.dtpye"},
      {[](nlohmann::json& m) { m["arrays"]["audio"]["shapes"] = {1}; }, "arrays.audio.shapes"},
      {[](nlohmann::json& m) { m["arrays"]["pose"] = m["arrays"]["poses"]; }, "arrays.pose"},
  };
  for (const auto& [edit, key] : edits) {
    nlohmann::json document = built;
    edit(document);
    std::ofstream(manifest_path) << document.dump();
    EXPECT_EQ(test::input_error_of([&] { Dataset::open(root / "ds"); }), manifest + ": " + key + ": is not a known setting");
  }
}

TEST(DatasetSources, AnUnknownKeyInAnIndexIsRefusedNamingTheFileAndTheKey) {
  const Fixture fx = write_ted_export("dataset-index-keys", 1);
  const fs::path index = fx.folder / "ted_export.json";
  EXPECT_EQ(find_dataset_source(fx.folder, "auto").clips.size(), 1u);  // as export_ted.py writes it
  nlohmann::json document = nlohmann::json::parse(bytes_of(index));
  document["clip"] = document["clips"];
  std::ofstream(index) << document.dump();
  EXPECT_EQ(build_error(fx.folder, fx.folder / "ds"), index.string() + ": clip: is not a known setting");
  document.erase("clip");
  document["clips"][0]["speakr"] = "x";
  std::ofstream(index) << document.dump();
  EXPECT_EQ(build_error(fx.folder, fx.folder / "ds"), index.string() + ": clips[0].speakr: is not a known setting");
}

TEST(DatasetSources, ASyntheticCorpusIndexLoadsAndAMisspeltKeyIsRefused) {
  const fs::path folder = test::scratch_dir("dataset-synth-index");
  write_synthetic_corpus({folder, 1, 3, 1, {}});
  EXPECT_EQ(find_dataset_source(folder, "auto").clips.size(), 1u);  // every key write_synthetic_corpus writes
  nlohmann::json document = nlohmann::json::parse(bytes_of(folder / "corpus.json"));
  document["seeds"] = 3;
  std::ofstream(folder / "corpus.json") << document.dump();
  EXPECT_EQ(build_error(folder, folder / "ds"), (folder / "corpus.json").string() + ": seeds: is not a known setting");
}

}  // namespace
}  // namespace gesturegen

namespace gesturegen {
namespace {

// The BEAT/GENEA form: STEM.bvh + STEM.wav + STEM.json, a bone map beside them.
TEST(DatasetBuild, BvhWavFolderIsImportedResampledAndSegmented) {
  const fs::path src = test::scratch_dir("dataset-bvh-src");
  const std::vector<test::FixtureJoint> joints = test::upper_body();
  std::vector<std::vector<double>> frames;
  const int source_frames = 30 * 6 + 1;  // 6 s at 30 fps → 91 frames at 15 fps → 6 segments
  for (int i = 0; i < source_frames; ++i) {
    std::vector<double> f(6 + 27, 0.0);
    f[1] = 100;
    f[6 + 3 * 3] = -70 + 40 * std::sin(i * 0.2);   // left arm swinging (LeftArm Z)
    f[6 + 3 * 6] = 70 + 30 * std::sin(i * 0.17);   // right arm (RightArm Z)
    f[6 + 3 * 7 + 2] = 20 + 30 * std::sin(i * 0.3);  // right elbow (RightForeArm Y)
    frames.push_back(f);
  }
  std::ofstream(src / "7_speaker_take1.bvh") << test::bvh_text(joints, frames, 1.0 / 30);
  write_wav(src / "7_speaker_take1.wav", tone(6 * 16000, 220));
  write_transcript_json(src / "7_speaker_take1.json", words_every(0.3, 6));
  std::ofstream(src / "bonemap.json") << R"({"format": "gesturegen-bonemap", "version": 1, "joints": {
      "spine": "Spine", "neck": "Neck", "nose": null, "head": "Head", "l_shoulder": "LeftArm",
      "l_elbow": "LeftForeArm", "l_wrist": "LeftHand", "r_shoulder": "RightArm",
      "r_elbow": "RightForeArm", "r_wrist": "RightHand"}})";
  DatasetBuildOptions options;
  options.source = src;
  options.out = test::scratch_dir("dataset-bvh") / "ds";
  options.val_fraction = 0;
  options.test_fraction = 0;
  const nlohmann::json manifest = build_dataset(options);
  EXPECT_EQ(manifest["source"]["format"], "bvh-wav");
  EXPECT_EQ(manifest["clips"][0]["frames"], 91);
  EXPECT_EQ(manifest["filters"]["segments"], segment_count(91));
  EXPECT_EQ(manifest["speakers"][0], "7");
  const auto dataset = Dataset::open(options.out);
  ASSERT_GT(dataset->size(Split::Train), 0);
  // Dataset frame: the spine points up (−y) in every stored pose.
  for (int64_t i = 0; i < dataset->size(Split::Train); ++i)
    for (int f = 0; f < 34; ++f) ASSERT_LT(dataset->segment(Split::Train, i).poses[27 * f + 1], -0.99f);
}

}  // namespace
}  // namespace gesturegen
