// The baseline families: each answers B × 34 × 27 from one SegmentInputs batch and names its
// loss terms; the network holds the baseline and no generator or dictionary; part sizes match
// sizes computed independently from the layer shapes; the seed track and the Trimodal speaker
// rules (unknown speaker = the training-frequency-weighted average) hold exactly.
#include <gtest/gtest.h>

#include <iostream>
#include <set>

#include "core/model/gesture_network.h"
#include "core/model/trimodal_baseline.h"
#include "test_support/baseline_configs.h"
#include "test_support/model_inputs.h"

using namespace gesturegen;

namespace {

SegmentInputs random_inputs(int64_t batch, uint64_t seed) {
  torch::manual_seed(seed);
  SegmentInputs in = test::segment_inputs(batch, torch::rand({batch, 128, 70}) * -80.0, torch::randn({batch, 384}),
                                          torch::randn({batch, 4, 27}) * 0.1);
  in.word_tokens = torch::randint(0, 50, {batch, kSegmentFrames}, torch::kInt64);
  in.audio = torch::randn({batch, int64_t(kSegmentAudioSamples)}) * 0.1;
  in.speaker = torch::arange(batch, torch::kInt64) % 4;
  return in;
}

// Parameters of a GRU layer stack, from its shapes: per direction and layer
// 3 gates × (hidden × input + hidden × hidden + 2 × hidden).
int64_t gru_parameters(int64_t input, int64_t hidden, int64_t layers, bool bidirectional) {
  const int64_t directions = bidirectional ? 2 : 1;
  int64_t total = 0;
  for (int64_t l = 0; l < layers; ++l) {
    const int64_t in = l == 0 ? input : hidden * directions;
    total += directions * 3 * (hidden * in + hidden * hidden + 2 * hidden);
  }
  return total;
}

}  // namespace

TEST(Baselines, EveryFamilyAnswers34FramesOfDirVecsAndNamesItsLossTerms) {
  const std::map<ModelFamily, std::set<std::string>> terms = {
      {ModelFamily::Seq2Seq, {"mse", "continuity", "variance"}},
      {ModelFamily::JointEmbedding, {"l1_speech", "l1_pose", "embedding_distance"}},
      {ModelFamily::Trimodal, {"huber", "kl"}}};
  for (ModelFamily family : test::kBaselineFamilies) {
    GestureNetwork net(test::tiny_baseline(family));
    const SegmentInputs in = random_inputs(3, 1);
    net->eval();
    auto out = net->generate(in);
    EXPECT_EQ(out.poses.sizes(), (std::vector<int64_t>{3, 34, 27})) << to_string(family);
    EXPECT_FALSE(out.lookup.has_value());
    net->train();
    auto step = net->baseline()->training_step(in, torch::randn({3, 34, 27}) * 0.1);
    EXPECT_EQ(step.poses.sizes(), (std::vector<int64_t>{3, 34, 27}));
    EXPECT_TRUE(step.poses.requires_grad());
    std::set<std::string> names;
    for (const auto& term : step.losses) {
      names.insert(term.name);
      EXPECT_EQ(term.value.dim(), 0) << term.name;
      EXPECT_TRUE(std::isfinite(term.value.item<double>())) << term.name;
    }
    EXPECT_EQ(names, terms.at(family)) << to_string(family);
  }
}

TEST(Baselines, NetworkHoldsTheBaselineInsteadOfGeneratorAndDictionary) {
  for (ModelFamily family : test::kBaselineFamilies) {
    GestureNetwork net(test::tiny_baseline(family));
    EXPECT_TRUE(net->baseline());
    EXPECT_FALSE(net->generator());
    EXPECT_FALSE(net->dictionary());
    EXPECT_TRUE(net->pose_autoencoder());
    EXPECT_EQ(bool(net->discriminator()), family == ModelFamily::Trimodal) << to_string(family);
    std::set<std::string> prefixes;
    for (const auto& item : net->named_parameters()) prefixes.insert(item.key().substr(0, item.key().find('.')));
    std::set<std::string> expected = {"pose_autoencoder", "baseline"};
    if (family == ModelFamily::Trimodal) expected.insert("discriminator");
    EXPECT_EQ(prefixes, expected);
    const auto counts = net->parameter_counts();
    EXPECT_EQ(counts["family"], to_string(family));
    int64_t parts = 0;
    for (const auto& [name, n] : counts["baseline"].items()) parts += n.get<int64_t>();
    EXPECT_EQ(counts["generator_total"].get<int64_t>(), parts) << counts.dump();
    EXPECT_EQ(counts["generator_total"].get<int64_t>(), parameter_count(*net->baseline()));
    EXPECT_EQ(counts["memory_floats"], 0);
  }
  // The memory GAN is unchanged: a generator, no baseline.
  GestureNetwork gan(test::config_file("tiny"));
  EXPECT_FALSE(gan->baseline());
  EXPECT_TRUE(gan->generator());
}

TEST(Baselines, PresetPartSizesMatchTheirLayerShapes) {
  for (ModelFamily family : test::kBaselineFamilies) {
    const ModelConfig c = test::config_file(test::preset_of(family));
    const auto counts = GestureNetwork(c)->parameter_counts();
    std::cout << test::preset_of(family) << " " << counts.dump() << "\n";
    const auto& b = c.baseline;
    const auto& parts = counts["baseline"];
    if (family == ModelFamily::Seq2Seq) {
      EXPECT_EQ(parts["word_embedding"], 8192 * 300);
      EXPECT_EQ(parts["encoder"], gru_parameters(300, 200, 2, true));  // 1,324,800
      // pose input (28 → H), attention (H×H + b, H×H, H), decoder GRU over [input, context], output.
      EXPECT_EQ(parts["decoder"], (28 * 200 + 200) + (200 * 200 + 200) + 200 * 200 + 200 +
                                      gru_parameters(400, 200, 2, false) + (200 * 27 + 27));
    } else if (family == ModelFamily::Trimodal) {
      EXPECT_EQ(b.hidden, 300);
      EXPECT_EQ(b.layers, 4);
      // 4 convs of kernel 15 (1→16→32→64→32) with biases, 3 BatchNorms (weight + bias each).
      EXPECT_EQ(parts["audio_encoder"], (15 * 1 * 16 + 16) + (15 * 16 * 32 + 32) + (15 * 32 * 64 + 64) +
                                            (15 * 64 * 32 + 32) + 2 * (16 + 32 + 64));
      // 4 levels × 2 convs of 300 × 300 × 3 (+ bias), no shortcut (300 in, 300 out), linear 300 → 32.
      EXPECT_EQ(parts["text_encoder"], 4 * 2 * (300 * 300 * 3 + 300) + (300 * 32 + 32));
      EXPECT_EQ(parts["decoder"], gru_parameters(27 + 1 + 32 + 32 + 16, 300, 4, true) + (300 * 150 + 150) + (150 * 27 + 27));
    } else {
      EXPECT_EQ(b.embedding_dims, 32);
      EXPECT_EQ(parts["decoder"], gru_parameters(32 + 28, 200, 2, true) + (200 * 27 + 27));
    }
  }
}

TEST(Baselines, SeedTrackHoldsTheSeedAndItsFlagOnlyWhereGiven) {
  SegmentInputs in = test::segment_inputs(2, torch::zeros({2, 128, 70}), torch::zeros({2, 384}),
                                          torch::arange(2 * 4 * 27, torch::kFloat).reshape({2, 4, 27}) + 1);
  in.seed_mask = torch::tensor({1.f, 0.f});
  auto track = seed_track(in);
  ASSERT_EQ(track.sizes(), (std::vector<int64_t>{2, 34, 28}));
  EXPECT_TRUE(torch::equal(track[0].narrow(0, 0, 4).narrow(1, 0, 27), in.seed[0]));
  EXPECT_TRUE(torch::equal(track[0].narrow(0, 0, 4).select(1, 27), torch::ones({4})));
  EXPECT_EQ(track[0].narrow(0, 4, 30).abs().sum().item<float>(), 0.f);
  EXPECT_EQ(track[1].abs().sum().item<float>(), 0.f) << "no seed: zeros and flag 0 everywhere";
}

TEST(Baselines, TrimodalAudioEncoderTurnsOneSegmentOfWaveformIntoExactly34Frames) {
  ModelConfig c = test::tiny_baseline(ModelFamily::Trimodal);
  TrimodalBaselineImpl trimodal(c);
  trimodal.eval();
  auto features = trimodal.encode_audio(torch::randn({2, int64_t(kSegmentAudioSamples)}));
  EXPECT_EQ(features.sizes(), (std::vector<int64_t>{2, 34, c.baseline.embedding_dims}));
  EXPECT_EQ(trimodal.encode_text(torch::zeros({2, 34}, torch::kInt64)).sizes(),
            (std::vector<int64_t>{2, 34, c.baseline.embedding_dims}));
}

TEST(Baselines, TrimodalUnknownSpeakerIsTheTrainingFrequencyWeightedAverageSpeaker) {
  GestureNetwork net(test::tiny_baseline(ModelFamily::Trimodal));
  net->eval();
  SegmentInputs in = random_inputs(1, 2);
  auto as_speaker = [&](int64_t speaker) {
    in.speaker = torch::full({1}, speaker, torch::kInt64);
    return net->generate(in).poses;
  };
  auto frequency = net->baseline()->named_buffers()["speaker_frequency"];
  // Before training every speaker counts the same; the answer is deterministic.
  EXPECT_TRUE(torch::equal(as_speaker(-1), as_speaker(-1)));
  EXPECT_FALSE(torch::allclose(as_speaker(-1), as_speaker(2)));
  // When only speaker 2 was seen in training, the unknown speaker is speaker 2.
  frequency.zero_();
  frequency[2] = 5;
  EXPECT_TRUE(torch::allclose(as_speaker(-1), as_speaker(2), 1e-6, 1e-6));
  // An index past the embedding is unknown too.
  EXPECT_TRUE(torch::equal(as_speaker(-1), as_speaker(99)));
  // Training counts speakers: two samples of speaker 1, one of speaker 3.
  frequency.zero_();
  net->train();
  SegmentInputs batch = random_inputs(3, 3);
  batch.speaker = torch::tensor({1, 3, 1}, torch::kInt64);
  net->baseline()->training_step(batch, torch::zeros({3, 34, 27}));
  EXPECT_TRUE(torch::equal(frequency, torch::tensor({0.f, 2.f, 0.f, 1.f})));
}

TEST(Baselines, Seq2SeqReadsTheWordsAndTheSeed) {
  GestureNetwork net(test::tiny_baseline(ModelFamily::Seq2Seq));
  net->eval();
  torch::NoGradGuard no_grad;
  SegmentInputs in = random_inputs(1, 4);
  const auto base = net->generate(in).poses;
  SegmentInputs other_words = in;
  other_words.word_tokens = torch::randint(50, 100, {1, 34}, torch::kInt64);
  EXPECT_FALSE(torch::allclose(net->generate(other_words).poses, base));
  SegmentInputs no_seed = in;
  no_seed.seed_mask = torch::zeros({1});
  EXPECT_FALSE(torch::allclose(net->generate(no_seed).poses, base));
  // Without a seed, the seed's values do not matter.
  SegmentInputs other_seed = no_seed;
  other_seed.seed = torch::randn({1, 4, 27});
  EXPECT_TRUE(torch::equal(net->generate(other_seed).poses, net->generate(no_seed).poses));
}
