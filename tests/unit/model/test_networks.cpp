// Shapes and sizes of the networks: every backbone maps a 128 × 70 log-Mel segment to 34
// per-frame features; the generator outputs 34 × 27; the paper's sizes (AST ≈ 6 M, Mixed > 10 M)
// hold for the presets; the no-dictionary config has no memory and a smaller decoder input.
#include <gtest/gtest.h>

#include <iostream>

#include "core/model/gesture_network.h"
#include "test_support/model_inputs.h"
#include "test_support/test_paths.h"

using namespace gesturegen;

namespace {
ModelConfig preset(const std::string& name) {
  return read_model_config(test::source_dir() / "assets" / "configs" / (name + ".json"));
}
}  // namespace

TEST(Networks, EveryBackboneGivesPerFrameFeaturesAndPoses) {
  for (auto backbone : {AudioBackbone::UNet, AudioBackbone::AST, AudioBackbone::Mixed}) {
    ModelConfig c = preset("tiny");
    c.generator.backbone = backbone;
    GestureNetwork net(c);
    net->eval();
    auto mel = torch::rand({3, 128, 70}) * -80.0;
    auto u = net->generator()->audio_encoder()->forward(mel);
    EXPECT_EQ(u.sizes(), (std::vector<int64_t>{3, 34, c.generator.audio_feature_dims})) << to_string(backbone);
    auto out = net->generate(test::segment_inputs(3, mel, torch::randn({3, 384}), torch::zeros({3, 4, 27})));
    EXPECT_EQ(out.poses.sizes(), (std::vector<int64_t>{3, 34, 27}));
    ASSERT_TRUE(out.lookup.has_value());
    EXPECT_EQ(out.lookup->value.sizes(), (std::vector<int64_t>{3, 32}));
  }
}

TEST(Networks, PoseAutoencoderHasA32DimLatent) {
  PoseAutoencoder ae(PoseAutoencoderConfig{});
  ae->eval();
  auto poses = torch::randn({2, 34, 27});
  EXPECT_EQ(ae->encode(poses).sizes(), (std::vector<int64_t>{2, 32}));
  EXPECT_EQ(ae->forward(poses).sizes(), (std::vector<int64_t>{2, 34, 27}));
}

TEST(Networks, PresetSizesMatchThePaper) {
  const int64_t unet = GestureNetwork(preset("unet-dynamic"))->parameter_counts()["audio_encoder"];
  const int64_t ast = GestureNetwork(preset("ast-dynamic"))->parameter_counts()["audio_encoder"];
  const int64_t mixed = GestureNetwork(preset("mixed-dynamic"))->parameter_counts()["audio_encoder"];
  std::cout << "audio encoder parameters: unet " << unet << ", ast " << ast << ", mixed " << mixed << "\n";
  for (const char* name : {"unet-dynamic", "ast-dynamic", "mixed-dynamic", "speech2gesture"})
    std::cout << name << " " << GestureNetwork(preset(name))->parameter_counts().dump() << "\n";
  EXPECT_GT(ast, 5'000'000);
  EXPECT_LT(ast, 7'000'000);
  EXPECT_GT(mixed, 10'000'000);
}

TEST(Networks, NoDictionaryConfigIsTheSameGeneratorWithoutMemory) {
  ModelConfig with = preset("tiny"), without = preset("tiny");
  without.dictionary.enabled = false;
  GestureNetwork a(with), b(without);
  EXPECT_TRUE(a->dictionary());
  EXPECT_FALSE(b->dictionary());
  EXPECT_EQ(b->parameter_counts()["memory_floats"], 0);
  // Only the decoder's first conv differs: it sees 32 fewer channels.
  const int64_t first_conv_difference = 32 * with.generator.decoder_channels * 3;
  EXPECT_EQ(a->parameter_counts()["decoder"].get<int64_t>() - b->parameter_counts()["decoder"].get<int64_t>(),
            first_conv_difference);
  EXPECT_EQ(a->parameter_counts()["audio_encoder"], b->parameter_counts()["audio_encoder"]);
  b->eval();
  auto out = b->generate(test::segment_inputs(1, torch::zeros({1, 128, 70}), torch::zeros({1, 384})));
  EXPECT_FALSE(out.lookup.has_value());
  EXPECT_EQ(out.poses.sizes(), (std::vector<int64_t>{1, 34, 27}));
}

TEST(Networks, SameConfigGivesTheSameInitialWeights) {
  GestureNetwork a(preset("tiny")), b(preset("tiny"));
  auto pa = a->named_parameters(), pb = b->named_parameters();
  for (const auto& item : pa) EXPECT_TRUE(torch::equal(item.value(), pb[item.key()])) << item.key();
  EXPECT_TRUE(torch::equal(a->dictionary()->keys(), b->dictionary()->keys()));
}
