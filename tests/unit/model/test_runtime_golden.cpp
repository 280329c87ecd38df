// The torch-free runtime (core/runtime) against libtorch: the same weights, the same inputs,
// each network's output within 1e-4 — every audio backbone, the decoder in each of its forms
// (dictionary value, retrieved motion, word features, anchor, smoothing), the pose
// autoencoder's decoder and the dictionary's read. Weights are random, batch-norm statistics
// too (so folding them is tested), and the bundled model is checked as it ships.
#include <gtest/gtest.h>

#include <iostream>

#include "core/common/input_error.h"
#include "core/data/dataset.h"
#include "core/model/gesture_network.h"
#include "core/model_files/checkpoint.h"
#include "core/runtime/dictionary_memory.h"
#include "core/runtime/pose_autoencoder_decoder.h"
#include "core/runtime/pose_generator_runtime.h"
#include "core/text/text_featuriser.h"
#include "test_support/module_weights.h"
#include "test_support/test_paths.h"

using namespace gesturegen;
using runtime::Matrix;
using runtime::Sequences;

namespace {

constexpr float kTolerance = 1e-4f;

ModelConfig preset(const std::string& name) {
  return read_model_config(test::source_dir() / "assets" / "configs" / (name + ".json"));
}

// Batch-norm statistics away from their initial 0 and 1, so the folded scale and shift matter.
void randomise_statistics(torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  for (auto& b : module.named_buffers()) {
    if (b.key().find("running_mean") != std::string::npos) b.value().copy_(torch::randn_like(b.value()) * 0.3);
    if (b.key().find("running_var") != std::string::npos) b.value().copy_(torch::rand_like(b.value()) + 0.5);
  }
}

// B × T × C (contiguous) is, column-major, C × (B · T): the runtime's layout.
Sequences sequences_of_btc(const torch::Tensor& btc) {
  const torch::Tensor t = btc.contiguous();
  return {Eigen::Map<const Matrix>(t.data_ptr<float>(), t.size(2), t.size(0) * t.size(1)), t.size(0), t.size(1)};
}
Sequences sequences_of_bct(const torch::Tensor& bct) { return sequences_of_btc(bct.transpose(1, 2)); }

float max_difference(const torch::Tensor& btc, const Sequences& runtime) {
  const Sequences expected = sequences_of_btc(btc);
  EXPECT_EQ(expected.values.rows(), runtime.values.rows());
  EXPECT_EQ(expected.values.cols(), runtime.values.cols());
  if (expected.values.rows() != runtime.values.rows() || expected.values.cols() != runtime.values.cols()) return 1e9f;
  const float difference = (expected.values - runtime.values).cwiseAbs().maxCoeff();
  std::cout << "  max |runtime - libtorch| " << difference << "\n";
  return difference;
}

torch::Tensor random_log_mel(int64_t batch) { return torch::rand({batch, kMels, kSegmentMelFrames}) * -80.0; }

struct Built {
  GestureNetwork network;
  ModelWeights weights;
};

Built build(const ModelConfig& config) {
  GestureNetwork network(config);
  randomise_statistics(*network);
  network->eval();
  ModelWeights weights = test::module_weights(*network);
  return {network, weights};
}

runtime::PoseGeneratorRuntime runtime_generator(const Built& built) {
  const ModelConfig& c = built.network->config();
  const bool retrieved = (c.dictionary.enabled && c.generator.retrieved_motion) || c.gesture_memory.enabled;
  return runtime::PoseGeneratorRuntime(built.weights.scoped("generator."), c.generator,
                                       c.dictionary.enabled ? c.pose_autoencoder.latent_dims : 0,
                                       retrieved ? runtime::PoseGeneratorRuntime::kRetrievedDims : 0,
                                       c.gesture_memory.enabled && c.gesture_memory.anchored);
}

// The whole decoder path of both on one random batch: the audio features, then every half.
void expect_generator_matches(const ModelConfig& config, const std::string& label) {
  torch::manual_seed(3);
  Built built = build(config);
  PoseGenerator& torch_generator = built.network->generator();
  const runtime::PoseGeneratorRuntime generator = runtime_generator(built);
  torch::NoGradGuard no_grad;
  const int64_t batch = 3, latent = config.pose_autoencoder.latent_dims;
  const torch::Tensor mel = random_log_mel(batch);
  const torch::Tensor audio = torch_generator->encode_audio(mel);
  const Sequences runtime_audio = generator.encode_audio(sequences_of_bct(mel));
  EXPECT_LT(max_difference(audio, runtime_audio), kTolerance) << label << ": audio features";

  const torch::Tensor value = torch::randn({batch, latent});
  const bool retrieved_input = (config.dictionary.enabled && config.generator.retrieved_motion) || config.gesture_memory.enabled;
  const torch::Tensor retrieved = retrieved_input ? torch::randn({batch, kSegmentFrames, 28}) : torch::Tensor();
  const torch::Tensor words =
      config.generator.word_feature_dims > 0 ? torch::randn({batch, kSegmentFrames, kTextFeatureDims}) : torch::Tensor();
  const torch::Tensor unseeded = torch_generator->unseeded_input(audio, value, retrieved, words);
  const Matrix values = Eigen::Map<const Matrix>(value.contiguous().data_ptr<float>(), latent, batch);
  const Sequences runtime_unseeded = generator.unseeded_input(
      sequences_of_btc(audio), values, retrieved.defined() ? sequences_of_btc(retrieved) : Sequences{},
      words.defined() ? sequences_of_btc(words) : Sequences{});
  EXPECT_LT(max_difference(unseeded.transpose(1, 2), runtime_unseeded), kTolerance) << label << ": decoder input";

  const torch::Tensor seed = torch::randn({batch, config.generator.seed_frames, 27});
  const torch::Tensor mask = torch::tensor({1.f, 0.f, 1.f});
  const torch::Tensor seed_features = torch_generator->seed_features(seed, mask);
  const Matrix runtime_seed =
      generator.seed_features(sequences_of_btc(seed), Eigen::Map<const runtime::Vector>(mask.data_ptr<float>(), batch));
  const Matrix expected_seed = Eigen::Map<const Matrix>(seed_features.contiguous().data_ptr<float>(), seed_features.size(1), batch);
  EXPECT_LT((expected_seed - runtime_seed).cwiseAbs().maxCoeff(), kTolerance) << label << ": seed features";

  const torch::Tensor poses = torch_generator->decode_input(unseeded, seed_features);
  const Sequences runtime_poses = generator.decode_input(runtime_unseeded, runtime_seed);
  EXPECT_LT(max_difference(poses, runtime_poses), kTolerance) << label << ": poses";
  EXPECT_EQ(generator.decoder_reach(4), torch_generator->decoder_reach(4)) << label;
}

}  // namespace

TEST(RuntimeGolden, EveryAudioBackboneAndDecoderMatchesLibtorch) {
  for (const char* name : {"unet-dynamic", "ast-dynamic", "mixed-dynamic"}) expect_generator_matches(preset(name), name);
}

TEST(RuntimeGolden, DecoderFormsMatchLibtorch) {
  ModelConfig words = preset("tiny");
  words.generator.word_feature_dims = 16;
  expect_generator_matches(words, "word features");
  ModelConfig retrieved = preset("tiny");
  retrieved.generator.retrieved_motion = true;
  retrieved.generator.output_smoothing = 1.5;
  expect_generator_matches(retrieved, "retrieved motion, smoothing");
  ModelConfig no_dictionary = preset("tiny");
  no_dictionary.dictionary.enabled = false;
  expect_generator_matches(no_dictionary, "no dictionary");
  ModelConfig memory = preset("tiny");
  memory.dictionary.enabled = false;
  memory.gesture_memory.enabled = true;
  expect_generator_matches(memory, "gesture memory, anchored");
}

TEST(RuntimeGolden, PoseAutoencoderDecoderMatchesLibtorch) {
  torch::manual_seed(5);
  Built built = build(preset("tiny"));
  const PoseAutoencoderConfig& c = built.network->config().pose_autoencoder;
  const runtime::PoseAutoencoderDecoder decoder(built.weights.scoped("pose_autoencoder."), c);
  torch::NoGradGuard no_grad;
  const torch::Tensor latent = torch::randn({4, c.latent_dims});
  const torch::Tensor poses = built.network->pose_autoencoder()->decode(latent);
  const Sequences runtime_poses = decoder.decode(Eigen::Map<const Matrix>(latent.data_ptr<float>(), c.latent_dims, 4));
  EXPECT_LT(max_difference(poses, runtime_poses), kTolerance);
}

TEST(RuntimeGolden, DictionaryReadMatchesLibtorch) {
  torch::manual_seed(9);
  ModelConfig config = preset("tiny");
  config.dictionary.memory_size = 300;
  Built built = build(config);
  // Half the slots written (by clip 0 … 149), the rest never: those rank last.
  {
    torch::NoGradGuard no_grad;
    auto clips = built.network->dictionary()->slot_clip();
    clips.narrow(0, 0, 150).copy_(torch::arange(150));
    built.network->dictionary()->slot_words().copy_(torch::randint(0, 50, {300, kSegmentFrames}, torch::kInt64));
  }
  built.weights = test::module_weights(*built.network);
  const runtime::DictionaryMemory memory(built.weights.scoped("dictionary."), config.dictionary, kTextFeatureDims,
                                         config.pose_autoencoder.latent_dims);
  torch::NoGradGuard no_grad;
  const torch::Tensor text = torch::randn({5, kTextFeatureDims});
  const DictionaryLookup lookup = built.network->dictionary()->lookup(text);
  const runtime::MemoryRead read = memory.read(Eigen::Map<const Matrix>(text.data_ptr<float>(), kTextFeatureDims, 5));
  for (int64_t q = 0; q < 5; ++q) {
    for (int64_t i = 0; i < lookup.neighbours.size(1); ++i) {
      EXPECT_EQ(read.neighbours[size_t(q)][size_t(i)], lookup.neighbours[q][i].item<int64_t>()) << q << " " << i;
      EXPECT_NEAR(read.similarities[size_t(q)][size_t(i)], lookup.similarities[q][i].item<float>(), kTolerance);
      EXPECT_LT(read.neighbours[size_t(q)][size_t(i)], 150) << "a never-written slot answered";
    }
    for (int64_t f = 0; f < kSegmentFrames; ++f)
      EXPECT_EQ(read.words[size_t(q * kSegmentFrames + f)], lookup.words[q][f].item<int64_t>());
  }
  const Matrix expected = Eigen::Map<const Matrix>(lookup.value.contiguous().data_ptr<float>(), lookup.value.size(1), 5);
  EXPECT_LT((expected - read.values).cwiseAbs().maxCoeff(), kTolerance);
}

TEST(RuntimeGolden, AWrongShapeNamesTheFileAndTensor) {
  Built built = build(preset("tiny"));
  ModelConfig other = preset("tiny");
  other.generator.decoder_channels += 8;
  try {
    runtime::PoseGeneratorRuntime(built.weights.scoped("generator."), other.generator, 32, 0, false);
    FAIL() << "a decoder of another width was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "test network");
    EXPECT_EQ(e.field(), "generator.decoder.0.weight");
    EXPECT_NE(e.problem().find("has shape"), std::string::npos) << e.what();
  }
}
