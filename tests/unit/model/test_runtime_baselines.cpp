// The runtime's baselines (core/runtime/baseline_networks.h) against the libtorch modules they
// mirror: each family, with the shipped preset's sizes and a smaller variant, random weights and
// batch-norm statistics, gives the poses BaselineImpl::forward gives in eval mode to within 1e-4,
// from the same batch with and without seeds (and, for Trimodal, known, unknown and out-of-range
// speakers); their GRU gives torch::nn::GRU's output and final states. Weights that do not fit
// the config are refused naming the file and the tensor.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <string>

#include "core/common/input_error.h"
#include "core/model/gesture_network.h"
#include "core/model/synced_batch_norm.h"
#include "core/runtime/baseline_networks.h"
#include "core/runtime/gru.h"
#include "core/skeleton/ted10.h"
#include "core/text/word_token.h"
#include "test_support/baseline_configs.h"
#include "test_support/input_error_of.h"
#include "test_support/model_inputs.h"

using namespace gesturegen;

namespace {

constexpr double kTolerance = 1e-4;
constexpr int64_t kBatch = 3;
constexpr int64_t kSeedFrames = 4;

struct WeightArrays {
  std::map<std::string, FloatArray> floats;
  std::map<std::string, WholeNumberArray> whole_numbers;
  ModelWeights weights(const std::string& source) const { return ModelWeights(floats, whole_numbers, {}, source); }
};

// The network's parameters and buffers under the names a model file gives them (checkpoint.cpp
// writes named_parameters() and named_buffers()).
WeightArrays arrays_of(torch::nn::Module& network) {
  WeightArrays out;
  auto take = [&](const std::string& name, const torch::Tensor& tensor) {
    const torch::Tensor t = tensor.detach().contiguous();
    const std::vector<int64_t> shape(t.sizes().begin(), t.sizes().end());
    if (t.scalar_type() == torch::kInt64) {
      out.whole_numbers[name] = {shape, std::vector<int64_t>(t.data_ptr<int64_t>(), t.data_ptr<int64_t>() + t.numel())};
    } else {
      const torch::Tensor f = t.to(torch::kFloat32).contiguous();
      out.floats[name] = {shape, std::vector<float>(f.data_ptr<float>(), f.data_ptr<float>() + f.numel())};
    }
  };
  for (const auto& item : network.named_parameters()) take(item.key(), item.value());
  for (const auto& item : network.named_buffers()) take(item.key(), item.value());
  return out;
}

// Batch norm as a trained network has it (not the identity a fresh one is), and for Trimodal
// training counts per speaker (some never seen) unless `untrained_speakers`.
void randomise_statistics(GestureNetwork& net, bool untrained_speakers) {
  torch::NoGradGuard no_grad;
  for (const auto& module : net->baseline()->modules()) {
    if (auto* norm = dynamic_cast<SyncedBatchNorm1dImpl*>(module.get())) {
      norm->weight.uniform_(0.5, 1.5);
      norm->bias.uniform_(-0.3, 0.3);
      norm->running_mean.uniform_(-0.2, 0.2);
      norm->running_var.uniform_(0.5, 2.0);
    }
  }
  for (auto& item : net->baseline()->named_buffers())
    if (item.key() == "speaker_frequency" && !untrained_speakers)
      item.value().copy_(torch::randint(0, 3, item.value().sizes()).to(torch::kFloat32) * 10);
}

SegmentInputs random_batch(const BaselineConfig& config, bool seeded, uint64_t seed) {
  torch::manual_seed(seed);
  SegmentInputs in = test::segment_inputs(kBatch, torch::rand({kBatch, 128, 70}) * -80.0, torch::randn({kBatch, 384}));
  in.word_tokens = torch::randint(0, kWordTokenCount, {kBatch, kSegmentFrames}, torch::kInt64);
  in.word_tokens.narrow(1, 20, 6).zero_();  // a silence: pad tokens
  in.audio = torch::randn({kBatch, int64_t(kSegmentAudioSamples)}) * 0.1;
  // A known speaker, generation's unknown one, and one past the table.
  in.speaker = torch::tensor({int64_t(1), int64_t(-1), config.speaker_count + 3});
  if (seeded) {
    in.seed = torch::randn({kBatch, kSeedFrames, ted10::kPoseDims}) * 0.2;
    in.seed_mask = torch::tensor({1.f, 0.f, 1.f});  // mixed: a sample without a seed beside two with
  } else {
    in.seed = torch::zeros({kBatch, kSeedFrames, ted10::kPoseDims});
    in.seed_mask = torch::zeros({kBatch});
  }
  return in;
}

// B × C × T (or, `time_major`, B × T × C) → C × (B · T), the runtime's layout.
runtime::Sequences sequences_of(const torch::Tensor& x, bool time_major) {
  const torch::Tensor t = (time_major ? x : x.transpose(1, 2)).contiguous();  // B × T × C
  return {Eigen::Map<const runtime::Matrix>(t.data_ptr<float>(), t.size(2), t.size(0) * t.size(1)), t.size(0), t.size(1)};
}

runtime::SegmentBatch batch_of(const SegmentInputs& in) {
  runtime::SegmentBatch batch;
  batch.batch = in.log_mel.size(0);
  batch.log_mel = sequences_of(in.log_mel, false);
  const torch::Tensor audio = in.audio.contiguous();
  batch.audio = Eigen::Map<const runtime::Matrix>(audio.data_ptr<float>(), audio.size(1), audio.size(0));
  const torch::Tensor words = in.word_tokens.contiguous();
  batch.word_tokens.assign(words.data_ptr<int64_t>(), words.data_ptr<int64_t>() + words.numel());
  batch.speaker.assign(in.speaker.data_ptr<int64_t>(), in.speaker.data_ptr<int64_t>() + in.speaker.numel());
  batch.seed = sequences_of(in.seed, true);
  batch.seed_mask = Eigen::Map<const runtime::Vector>(in.seed_mask.contiguous().data_ptr<float>(), batch.batch);
  return batch;
}

// The smaller variant: one GRU layer (the presets have several), an odd width, a wider and
// deeper text TCN (dilations 1, 2, 4) and a speaker table that never saw training.
ModelConfig small_variant(ModelFamily family) {
  ModelConfig c = test::tiny_baseline(family);
  c.baseline.layers = 1;
  c.baseline.hidden = 23;
  c.baseline.text_levels = 3;
  c.baseline.text_kernel = 5;
  return c;
}

// max |runtime − libtorch| over the batch, with and without seeds; each case reported.
double largest_difference(const ModelConfig& config, const std::string& variant) {
  GestureNetwork net(config);
  randomise_statistics(net, variant == "small");
  net->eval();
  const WeightArrays arrays = arrays_of(*net);
  const auto runtime_network = runtime::read_baseline_network(arrays.weights("memory").scoped("baseline."), config);
  double largest = 0;
  for (bool seeded : {false, true}) {
    const SegmentInputs in = random_batch(config.baseline, seeded, seeded ? 7 : 8);
    torch::Tensor expected;
    {
      torch::NoGradGuard no_grad;
      expected = net->baseline()->forward(in).contiguous();  // B × 34 × 27
    }
    const runtime::Sequences got = runtime_network->poses(batch_of(in));
    EXPECT_EQ(got.channels(), ted10::kPoseDims);
    EXPECT_EQ(got.batch, kBatch);
    EXPECT_EQ(got.frames, kSegmentFrames);
    const runtime::Matrix want = sequences_of(expected, true).values;
    const double difference = (got.values - want).cwiseAbs().maxCoeff();
    std::cout << to_string(config.family) << " (" << variant << ", " << (seeded ? "seeded" : "no seed")
              << "): max |runtime − libtorch| = " << difference << " (poses up to " << want.cwiseAbs().maxCoeff() << ")\n";
    largest = std::max(largest, difference);
  }
  return largest;
}

void expect_matches_libtorch(ModelFamily family) {
  EXPECT_LE(largest_difference(test::config_file(test::preset_of(family)), "preset"), kTolerance);
  EXPECT_LE(largest_difference(small_variant(family), "small"), kTolerance);
}

}  // namespace

TEST(RuntimeBaselines, GruGivesTorchsOutputAndFinalStatesFromAGivenInitialState) {
  torch::manual_seed(5);
  for (bool bidirectional : {false, true}) {
    torch::nn::GRU gru(torch::nn::GRUOptions(5, 7).num_layers(3).bidirectional(bidirectional).batch_first(true));
    gru->eval();
    const int64_t directions = bidirectional ? 2 : 1, frames = 11;
    const torch::Tensor x = torch::randn({kBatch, frames, 5}), h0 = torch::randn({3 * directions, kBatch, 7});
    torch::NoGradGuard no_grad;
    const auto [expected, expected_state] = gru->forward(x, h0);
    WeightArrays arrays;
    for (const auto& item : gru->named_parameters()) {
      const torch::Tensor t = item.value().contiguous();
      arrays.floats["gru." + item.key()] = {std::vector<int64_t>(t.sizes().begin(), t.sizes().end()),
                                            std::vector<float>(t.data_ptr<float>(), t.data_ptr<float>() + t.numel())};
    }
    const runtime::Gru runtime_gru = runtime::Gru::read(arrays.weights("memory"), "gru", 5, 7, 3, bidirectional);
    std::vector<runtime::Matrix> state;
    for (int64_t i = 0; i < 3 * directions; ++i) {
      const torch::Tensor h = h0[i].contiguous();  // batch × hidden → hidden × batch
      state.push_back(Eigen::Map<const runtime::Matrix>(h.data_ptr<float>(), 7, kBatch));
    }
    const runtime::Sequences got = runtime_gru(sequences_of(x, true), &state);
    EXPECT_LE((got.values - sequences_of(expected, true).values).cwiseAbs().maxCoeff(), kTolerance);
    ASSERT_EQ(state.size(), size_t(3 * directions));
    for (int64_t i = 0; i < 3 * directions; ++i) {
      const torch::Tensor h = expected_state[i].contiguous();
      EXPECT_LE((state[size_t(i)] - Eigen::Map<const runtime::Matrix>(h.data_ptr<float>(), 7, kBatch)).cwiseAbs().maxCoeff(),
                kTolerance)
          << "state " << i;
    }
  }
}

TEST(RuntimeBaselines, Seq2SeqGivesLibtorchsEvalPosesWithAndWithoutSeeds) { expect_matches_libtorch(ModelFamily::Seq2Seq); }

TEST(RuntimeBaselines, JointEmbeddingGivesLibtorchsEvalPosesWithAndWithoutSeeds) {
  expect_matches_libtorch(ModelFamily::JointEmbedding);
}

TEST(RuntimeBaselines, TrimodalGivesLibtorchsEvalPosesForKnownUnknownAndOutOfRangeSpeakers) {
  expect_matches_libtorch(ModelFamily::Trimodal);
}

TEST(RuntimeBaselines, WeightsThatDoNotFitTheConfigAreRefusedNamingFileAndTensor) {
  const ModelConfig config = test::tiny_baseline(ModelFamily::Trimodal);
  GestureNetwork net(config);
  const WeightArrays arrays = arrays_of(*net);

  WeightArrays missing = arrays;
  ASSERT_EQ(missing.floats.erase("baseline.decoder.weight_hh_l1_reverse"), 1u);
  const std::string missing_message = test::input_error_of(
      [&] { runtime::read_baseline_network(missing.weights("trimodal.safetensors").scoped("baseline."), config); });
  EXPECT_NE(missing_message.find("trimodal.safetensors"), std::string::npos) << missing_message;
  EXPECT_NE(missing_message.find("baseline.decoder.weight_hh_l1_reverse"), std::string::npos) << missing_message;
  EXPECT_NE(missing_message.find("missing"), std::string::npos) << missing_message;

  WeightArrays reshaped = arrays;
  FloatArray& table = reshaped.floats.at("baseline.word_embedding.weight");
  table.shape = {kWordTokenCount / 2, 2 * config.baseline.word_embedding_dims};  // same count, wrong shape
  const std::string shape_message = test::input_error_of(
      [&] { runtime::read_baseline_network(reshaped.weights("trimodal.safetensors").scoped("baseline."), config); });
  EXPECT_NE(shape_message.find("trimodal.safetensors"), std::string::npos) << shape_message;
  EXPECT_NE(shape_message.find("baseline.word_embedding.weight"), std::string::npos) << shape_message;
  EXPECT_NE(shape_message.find("[4096, 16]"), std::string::npos) << shape_message;

  // A config whose sizes differ from the file's names the first tensor that disagrees.
  ModelConfig wider = config;
  wider.baseline.hidden += 1;
  const std::string config_message = test::input_error_of(
      [&] { runtime::read_baseline_network(arrays.weights("trimodal.safetensors").scoped("baseline."), wider); });
  EXPECT_NE(config_message.find("trimodal.safetensors: baseline."), std::string::npos) << config_message;
}

TEST(RuntimeBaselines, TrimodalRefusesAudioThatIsNotOneSegmentLong) {
  const ModelConfig config = test::tiny_baseline(ModelFamily::Trimodal);
  GestureNetwork net(config);
  const auto network = runtime::read_baseline_network(arrays_of(*net).weights("memory").scoped("baseline."), config);
  runtime::SegmentBatch batch = batch_of(random_batch(config.baseline, false, 3));
  batch.audio = runtime::Matrix::Zero(16000, kBatch);
  try {
    network->poses(batch);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("36267-sample"), std::string::npos) << error.what();
  }
}
