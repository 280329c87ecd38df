// Model configs: every preset parses and means what its name says; bad documents are refused
// with the field named; JSON round trip.
#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/model/model_config.h"
#include "test_support/test_paths.h"

using namespace gesturegen;

namespace {
ModelConfig preset(const std::string& name) {
  return read_model_config(test::source_dir() / "assets" / "configs" / (name + ".json"));
}
std::string error_of(const nlohmann::json& document) {
  try {
    parse_model_config(document, "c.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}
}  // namespace

TEST(ModelConfig, PaperPresetsHaveTheirBackboneAndMemoryMode) {
  for (const auto& [backbone, name] : std::vector<std::pair<AudioBackbone, std::string>>{
           {AudioBackbone::UNet, "unet"}, {AudioBackbone::AST, "ast"}, {AudioBackbone::Mixed, "mixed"}}) {
    const ModelConfig dynamic = preset(name + "-dynamic"), fixed = preset(name + "-static");
    EXPECT_EQ(dynamic.generator.backbone, backbone);
    EXPECT_EQ(fixed.generator.backbone, backbone);
    EXPECT_DOUBLE_EQ(dynamic.dictionary.delta, 0.8);
    EXPECT_DOUBLE_EQ(fixed.dictionary.delta, 0.0);
    for (const ModelConfig* c : {&dynamic, &fixed}) {
      EXPECT_TRUE(c->dictionary.enabled);
      EXPECT_DOUBLE_EQ(c->dictionary.triplet_margin, 0.3);
      EXPECT_DOUBLE_EQ(c->training.l1_weight, 100.0);
      EXPECT_DOUBLE_EQ(c->training.adversarial_weight, 10.0);
      EXPECT_DOUBLE_EQ(c->training.beta1, 0.5);
      EXPECT_DOUBLE_EQ(c->training.beta2, 0.999);
      EXPECT_EQ(c->generator.seed_frames, 4);
      EXPECT_EQ(c->pose_autoencoder.latent_dims, 32);
    }
  }
  EXPECT_FALSE(preset("speech2gesture").dictionary.enabled);
  EXPECT_TRUE(preset("tiny").dictionary.enabled);
}

TEST(ModelConfig, RoundTripsThroughJson) {
  ModelConfig c = preset("tiny");
  c.training.adversarial_loss = AdversarialLoss::LSGAN;
  c.generator.backbone = AudioBackbone::Mixed;
  const ModelConfig back = parse_model_config(model_config_to_json(c), "round trip");
  EXPECT_EQ(model_config_to_json(back), model_config_to_json(c));
  EXPECT_EQ(architecture_json(back), architecture_json(c));
}

TEST(ModelConfig, RefusesBadFieldsNamingThem) {
  EXPECT_NE(error_of({{"dictionary", {{"delta", -1}}}}).find("c.json: dictionary.delta"), std::string::npos);
  EXPECT_NE(error_of({{"dictionary", {{"memroy_size", 10}}}}).find("dictionary.memroy_size: is not a known setting"), std::string::npos);
  EXPECT_NE(error_of({{"generator", {{"backbone", "lstm"}}}}).find("generator.backbone: must be one of unet, ast, mixed"), std::string::npos);
  EXPECT_NE(error_of({{"dictionary", {{"memory_size", 4}, {"top_k", 8}}}}).find("dictionary.top_k"), std::string::npos);
  EXPECT_NE(error_of({{"version", 2}}).find("version"), std::string::npos);
  EXPECT_NE(error_of({{"training", {{"batch_size", 2.5}}}}).find("training.batch_size: must be a whole number"), std::string::npos);
  EXPECT_NE(error_of({{"generator", {{"ast", {{"model_dims", 30}, {"heads", 4}}}}}}).find("generator.ast.heads"), std::string::npos);
  EXPECT_EQ(error_of(nlohmann::json::object()), "");
}
