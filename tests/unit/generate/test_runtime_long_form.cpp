// Whole long-form clips on the torch-free runtime against libtorch's batched schedule: the same
// model file, speech and words, the same clip within 1e-4 — the bundled model as it ships, and
// random weights of a model with every decoder input (dictionary value, retrieved motion moved
// to its words, word features, smoothing), a gesture-memory model and every baseline, written to a
// file and read back by each side.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "core/generate/long_form_generation.h"
#include "core/gesture_memory/gesture_window.h"
#include "core/skeleton/ted10.h"
#include "core/model_files/checkpoint.h"
#include "core/runtime/runtime_long_form.h"
#include "core/text/text_featuriser.h"
#include "core/text/word_token.h"
#include "speechlike_signal.h"
#include "test_support/baseline_configs.h"
#include "test_support/test_paths.h"

using namespace gesturegen;

namespace {

constexpr float kClipTolerance = 1e-4f;

const Transcript kWords = {{"so", 0.3, 0.5},     {"this", 0.6, 0.9}, {"is", 1.0, 1.2}, {"where", 2.4, 2.8},
                           {"we", 4.0, 4.2},     {"start", 6.1, 6.7}, {"and", 8.8, 9.0}, {"end", 11.5, 12.0}};

void expect_same_clip(const std::filesystem::path& model_file, const TextFeaturiser& featuriser, double seconds,
                      const Transcript& words) {
  GestureNetwork network = load_checkpoint(model_file, torch::kCPU).network;
  const auto model = runtime::RuntimeModel::read(model_file);
  GenerationInput input;
  input.samples = test::speechlike(seconds);
  input.words = words;
  const PoseSequence expected = generate_gestures(network, input, featuriser);
  const PoseSequence got = runtime::generate_gestures(*model, input.samples, input.words, featuriser);
  ASSERT_EQ(got.rows(), expected.rows());
  std::cout << model_file.filename() << ", " << seconds << " s: max |runtime - libtorch| = "
            << (expected - got).cwiseAbs().maxCoeff() << "\n";
  EXPECT_LE((expected - got).cwiseAbs().maxCoeff(), kClipTolerance) << model_file << ", " << seconds << " s";
}

}  // namespace

TEST(RuntimeLongForm, BundledModelGivesLibtorchsClip) {
  const std::filesystem::path model = test::source_dir() / "assets" / "models" / "demo.safetensors";
  GestureNetwork network = load_checkpoint(model, torch::kCPU).network;
  const TextFeaturiser& featuriser = text_featuriser_for(network);
  expect_same_clip(model, featuriser, 13.0, kWords);
  expect_same_clip(model, featuriser, 0.5, {});
}

TEST(RuntimeLongForm, EveryDecoderInputGivesLibtorchsClip) {
  ModelConfig config = read_model_config(test::source_dir() / "assets" / "configs" / "tiny.json");
  config.generator.retrieved_motion = true;
  config.generator.output_smoothing = 1.0;
  config.generator.word_feature_dims = 8;
  config.dictionary.memory_size = 64;
  torch::manual_seed(11);
  GestureNetwork network(config);
  {
    // Words in the memory's slots, so the retrieved motion is moved by the words it shares.
    torch::NoGradGuard no_grad;
    network->dictionary()->slot_clip().copy_(torch::arange(64));
    std::vector<int64_t> tokens = {0};
    for (const TimedWord& w : kWords) tokens.push_back(word_token(w.word));
    const torch::Tensor picks = torch::randint(0, int64_t(tokens.size()), {64, 34}, torch::kInt64);
    network->dictionary()->slot_words().copy_(torch::tensor(tokens).index({picks}));
  }
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "gesturegen_runtime_long_form.safetensors";
  save_checkpoint(file, network, {});
  expect_same_clip(file, HashedTextFeaturiser{}, 9.7, kWords);
  std::filesystem::remove(file);
}

TEST(RuntimeLongForm, GestureMemoryModelGivesLibtorchsClipAtEveryStrength) {
  ModelConfig config = read_model_config(test::source_dir() / "assets" / "configs" / "tiny.json");
  config.dictionary.enabled = false;
  config.gesture_memory.enabled = true;
  const std::vector<std::string> entry_words = {"where", "start", "end", "this"};
  const int64_t n = int64_t(entry_words.size());
  config.gesture_memory.entries = n;
  config.gesture_memory.top_k = 2;
  config.gesture_memory.words = entry_words;
  config.gesture_memory.clips = {"a", "b", "c", "d"};
  torch::manual_seed(13);
  GestureNetwork network(config);
  const HashedTextFeaturiser featuriser;
  torch::Tensor keys = torch::empty({n, kTextFeatureDims});
  for (int64_t e = 0; e < n; ++e) {
    const TextFeature key = featuriser.featurise({entry_words[size_t(e)]});
    for (int d = 0; d < kTextFeatureDims; ++d) keys[e][d] = key[size_t(d)];
  }
  network->gesture_memory()->set(keys.to(torch::kFloat16),
                                 (torch::randn({n, kGestureWindowFrames, ted10::kPoseDims}) * 0.3).to(torch::kFloat16),
                                 torch::rand({n}) + 0.5, torch::arange(n, torch::kInt32), torch::arange(n, torch::kInt32),
                                 torch::full({n}, 20, torch::kInt32));
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "gesturegen_runtime_memory.safetensors";
  save_checkpoint(file, network, {});
  GestureNetwork loaded = load_checkpoint(file, torch::kCPU).network;
  const auto model = runtime::RuntimeModel::read(file);
  for (const float strength : {1.f, 0.4f}) {
    GenerationInput input;
    input.samples = test::speechlike(13.0);
    input.words = kWords;
    input.memory_strength = strength;
    const PoseSequence expected = generate_gestures(loaded, input, featuriser);
    const PoseSequence got = runtime::generate_gestures(*model, input.samples, input.words, featuriser, {std::nullopt, strength});
    ASSERT_EQ(got.rows(), expected.rows());
    EXPECT_LE((expected - got).cwiseAbs().maxCoeff(), kClipTolerance) << "strength " << strength;
  }
  std::filesystem::remove(file);
}

TEST(RuntimeLongForm, EveryBaselineGivesLibtorchsClip) {
  for (const ModelFamily family : {ModelFamily::Seq2Seq, ModelFamily::JointEmbedding, ModelFamily::Trimodal}) {
    torch::manual_seed(17);
    GestureNetwork network(test::tiny_baseline(family));
    const std::filesystem::path file = std::filesystem::temp_directory_path() / "gesturegen_runtime_baseline.safetensors";
    save_checkpoint(file, network, {});
    expect_same_clip(file, HashedTextFeaturiser{}, 7.3, kWords);
    std::filesystem::remove(file);
  }
}
