// The gesture memory at generation (core/generate/gesture_memory_generation.h): each spoken word
// finds its entries by its key, the track lands at the word's onset, the strength scales it, and
// the decoder reads it in both schedules.
#include <gtest/gtest.h>

#include "core/generate/gesture_memory_generation.h"
#include "core/gesture_memory/gesture_track.h"
#include "test_support/test_paths.h"
#include "unit/generate/speechlike_signal.h"

using namespace gesturegen;

namespace {

const std::vector<std::string> kEntryWords = {"big", "tree", "small"};

// The tiny config with the gesture memory in place of the dictionary, holding one entry per word
// of kEntryWords (keyed by the hashed featuriser's feature of the word alone, as its default
// words_in_context gives), entry e's window holding 0.1 · (e + 1) + 0.01 · k in every coordinate
// of frame k.
GestureNetwork network_with_entries(int top_k = 1) {
  ModelConfig config = read_model_config(test::source_dir() / "assets" / "configs" / "tiny.json");
  config.dictionary.enabled = false;
  config.gesture_memory.enabled = true;
  config.gesture_memory.entries = int64_t(kEntryWords.size());
  config.gesture_memory.top_k = top_k;
  config.gesture_memory.words = kEntryWords;
  config.gesture_memory.clips = {"source-0", "source-1", "source-2"};
  GestureNetwork network(config);
  const HashedTextFeaturiser featuriser;
  const int64_t n = int64_t(kEntryWords.size());
  torch::Tensor keys = torch::empty({n, kTextFeatureDims}), motion = torch::empty({n, kGestureWindowFrames, ted10::kPoseDims});
  for (int64_t e = 0; e < n; ++e) {
    const TextFeature key = featuriser.featurise({kEntryWords[size_t(e)]});
    for (int d = 0; d < kTextFeatureDims; ++d) keys[e][d] = key[size_t(d)];
    for (int k = 0; k < kGestureWindowFrames; ++k) motion[e][k].fill_(0.1f * float(e + 1) + 0.01f * float(k));
  }
  network->gesture_memory()->set(keys.to(torch::kFloat16), motion.to(torch::kFloat16), torch::ones({n}),
                                 torch::tensor({0, 1, 2}, torch::kInt32), torch::tensor({0, 1, 2}, torch::kInt32),
                                 torch::tensor({30, 40, 50}, torch::kInt32));
  return network;
}

GenerationInput speech_saying_small_then_big() {
  GenerationInput input;
  input.samples = test::speechlike(4.0);             // 60 frames, 2 units
  input.words = {{"small", 1.0, 1.4}, {"big", 2.0, 2.5}};  // onsets at frames 15 and 30
  return input;
}

}  // namespace

TEST(GestureMemoryGeneration, EachSpokenWordFindsTheEntryOfItsWordAndTheProvenanceNamesIt) {
  GestureNetwork network = network_with_entries();
  const HashedTextFeaturiser featuriser;
  const auto gestures = retrieve_spoken_gestures(network, speech_saying_small_then_big(), featuriser);
  ASSERT_EQ(gestures.size(), 2u);
  EXPECT_EQ(gestures[0].word.word, "small");
  EXPECT_EQ(gestures[0].word.onset, 15);
  ASSERT_EQ(gestures[0].entries.size(), 1u);
  EXPECT_EQ(gestures[0].entries[0].entry, 2);
  EXPECT_NEAR(gestures[0].entries[0].similarity, 1.f, 1e-3);  // float16 keys
  EXPECT_EQ(gestures[1].entries[0].entry, 0);
  const nlohmann::json followed = followed_gestures_json(network, gestures);
  ASSERT_EQ(followed.size(), 2u);
  EXPECT_EQ(followed[1]["word"], "big");
  EXPECT_EQ(followed[1]["frame"], 30);
  EXPECT_EQ(followed[1]["entries"][0]["from_clip"], "source-0");
  EXPECT_EQ(followed[1]["entries"][0]["from_word"], "big");
  EXPECT_EQ(followed[1]["entries"][0]["from_frame"], 30);
}

TEST(GestureMemoryGeneration, TheTrackLandsAtTheOnsetScaledByTheStrength) {
  GestureNetwork network = network_with_entries();
  const HashedTextFeaturiser featuriser;
  GenerationInput input = speech_saying_small_then_big();
  const torch::Tensor track = generation_gesture_track(network, input, featuriser, 64);
  // Frame 30 ("big"'s onset) is frame kGestureLeadFrames of entry 0's window, away from any other
  // word's window; confidence 1 (weight 1, the taper's middle).
  const float raw = 0.1f + 0.01f * float(kGestureLeadFrames);
  EXPECT_FLOAT_EQ(track[30][27].item<float>(), 1.f);
  EXPECT_NEAR(track[30][0].item<float>(), raw - ted10::mean_dir_vec()[0][0], 1e-3);
  EXPECT_EQ(track[30 + kGestureFollowFrames][27].item<float>(), 0.f);
  input.memory_strength = 0.5f;
  const torch::Tensor half = generation_gesture_track(network, input, featuriser, 64);
  EXPECT_FLOAT_EQ(half[30][27].item<float>(), 0.5f);
  EXPECT_NEAR(half[30][0].item<float>(), 0.5f * track[30][0].item<float>(), 1e-6);
  input.memory_strength = 0.f;
  EXPECT_EQ(generation_gesture_track(network, input, featuriser, 64).abs().sum().item<float>(), 0.f);
}

TEST(GestureMemoryGeneration, TheDecoderReadsTheTrackAndStrengthZeroIsNoTrack) {
  GestureNetwork network = network_with_entries();
  const HashedTextFeaturiser featuriser;
  GenerationInput input = speech_saying_small_then_big();
  const PoseSequence followed = generate_gestures(network, input, featuriser);
  input.memory_strength = 0.f;
  const PoseSequence audio_only = generate_gestures(network, input, featuriser);
  input.memory_strength = 1.f;
  input.gesture_entries = std::vector<std::vector<int64_t>>{{}, {}};
  const PoseSequence no_entries = generate_gestures(network, input, featuriser);
  EXPECT_TRUE(audio_only.isApprox(no_entries, 0.f));
  EXPECT_GT((followed - audio_only).cwiseAbs().maxCoeff(), 1e-3f) << "the track must reach the output";
  // Frames no window reaches (before "small"'s window opens at frame 9) do not move.
  EXPECT_LT((followed.topRows(5) - audio_only.topRows(5)).cwiseAbs().maxCoeff(), 1e-6f);
  // Given entries replace the words' own: "small" given "big"'s entry and the other way round.
  input.gesture_entries = std::vector<std::vector<int64_t>>{{0}, {2}};
  EXPECT_FALSE(generate_gestures(network, input, featuriser).isApprox(followed, 1e-4f));
  input.gesture_entries = std::vector<std::vector<int64_t>>{{2}, {0}};
  EXPECT_TRUE(generate_gestures(network, input, featuriser).isApprox(followed, 0.f));
  input.gesture_entries = std::vector<std::vector<int64_t>>{{2}};
  EXPECT_THROW(generate_gestures(network, input, featuriser), std::invalid_argument);
}

TEST(GestureMemoryGeneration, BatchedScheduleGivesTheSequentialClip) {
  GestureNetwork network = network_with_entries(2);
  const HashedTextFeaturiser featuriser;
  GenerationInput input;
  input.samples = test::speechlike(9.0);
  input.words = {{"small", 1.0, 1.4}, {"big", 2.0, 2.5}, {"tree", 3.9, 4.3}, {"big", 6.1, 6.6}};
  const PoseSequence batched = generate_gestures(network, input, featuriser, UnitSchedule::Batched);
  const PoseSequence sequential = generate_gestures(network, input, featuriser, UnitSchedule::Sequential);
  ASSERT_EQ(batched.rows(), sequential.rows());
  EXPECT_LE((batched - sequential).cwiseAbs().maxCoeff(), kScheduleTolerance);
}
