// Model configs: every preset parses and means what its name says; bad documents are refused
// with the field named; JSON round trip; every bundled config and the bundled model read as
// they did before the one JSON reader.
#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/common/json_file.h"
#include "core/model/model_config.h"
#include "core/model_files/checkpoint.h"
#include "core/model_files/safetensors.h"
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
// Whether every field of `part` is in `whole` with the same value (numbers compared by value).
bool holds(const nlohmann::json& whole, const nlohmann::json& part) {
  if (!part.is_object()) return whole == part;
  for (const auto& [key, value] : part.items())
    if (!whole.contains(key) || !holds(whole.at(key), value)) return false;
  return true;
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

TEST(ModelConfig, WordRetrievalRoundTripsButIsNotArchitecture) {
  ModelConfig c = preset("tiny");
  c.generator.word_feature_dims = 8;
  const nlohmann::json without = architecture_json(c);
  c.generator.word_retrieval_similarity = 0.5;
  c.generator.word_vocabulary = {"big", "you", "no"};
  const ModelConfig back = parse_model_config(model_config_to_json(c), "round trip");
  EXPECT_EQ(back.generator.word_retrieval_similarity, 0.5);
  EXPECT_EQ(back.generator.word_vocabulary, c.generator.word_vocabulary);
  // A model with and without it holds the same weights.
  EXPECT_EQ(architecture_json(back), without);
}

TEST(ModelConfig, RefusesBadWordRetrievalNamingTheField) {
  EXPECT_NE(error_of({{"generator", {{"word_retrieval_similarity", 0.5}}}}).find("generator.word_retrieval_similarity: needs word_feature_dims"),
            std::string::npos);
  EXPECT_NE(error_of({{"generator", {{"word_feature_dims", 8}, {"word_retrieval_similarity", 1.5}}}}).find("generator.word_retrieval_similarity"),
            std::string::npos);
  EXPECT_NE(error_of({{"generator", {{"word_feature_dims", 8}, {"word_vocabulary", {"big", 3}}}}}).find("generator.word_vocabulary: must hold non-empty strings"),
            std::string::npos);
  EXPECT_NE(error_of({{"generator", {{"word_vocabulary", "big"}}}}).find("generator.word_vocabulary: must be a list"), std::string::npos);
}

TEST(ModelConfig, RefusesBadFieldsNamingThem) {
  EXPECT_NE(error_of({{"dictionary", {{"delta", -1}}}}).find("c.json: dictionary.delta"), std::string::npos);
  EXPECT_NE(error_of({{"dictionary", {{"memroy_size", 10}}}}).find("dictionary.memroy_size: is not a known setting"), std::string::npos);
  EXPECT_NE(error_of({{"generator", {{"backbone", "lstm"}}}}).find("generator.backbone: must be one of unet, ast, mixed"), std::string::npos);
  EXPECT_NE(error_of({{"dictionary", {{"memory_size", 4}, {"top_k", 8}}}}).find("dictionary.top_k"), std::string::npos);
  EXPECT_NE(error_of({{"version", 2}}).find("version"), std::string::npos);
  EXPECT_NE(error_of({{"training", {{"batch_size", 2.5}}}}).find("training.batch_size: must be a whole number"), std::string::npos);
  EXPECT_NE(error_of({{"training", {{"word_audio_swap", 1.5}}}}).find("c.json: training.word_audio_swap"), std::string::npos);
  EXPECT_NE(error_of({{"training", {{"gan_epochs", 10}, {"average_last_epochs", 11}}}})
                .find("training.average_last_epochs: is 11 but gan_epochs is 10"),
            std::string::npos);
  EXPECT_EQ(error_of({{"training", {{"gan_epochs", 10}, {"average_last_epochs", 10}}}}), "");
  EXPECT_NE(error_of({{"generator", {{"ast", {{"model_dims", 30}, {"heads", 4}}}}}}).find("generator.ast.heads"), std::string::npos);
  EXPECT_EQ(error_of(nlohmann::json::object()), "");
}

TEST(ModelConfig, BaselinePresetsNameTheirFamilyAndHaveNoDictionary) {
  for (const auto& [family, name] : std::vector<std::pair<ModelFamily, std::string>>{
           {ModelFamily::Seq2Seq, "seq2seq"}, {ModelFamily::JointEmbedding, "joint-embedding"},
           {ModelFamily::Trimodal, "trimodal"}}) {
    const ModelConfig c = preset(name);
    EXPECT_EQ(c.family, family);
    EXPECT_EQ(to_string(c.family), name);
    EXPECT_FALSE(c.dictionary.enabled);
    // The pose autoencoder and its training equal the paper presets', so every system's FGD is
    // measured in the same latent space.
    const ModelConfig paper = preset("unet-dynamic");
    EXPECT_EQ(c.pose_autoencoder.latent_dims, paper.pose_autoencoder.latent_dims);
    EXPECT_EQ(c.pose_autoencoder.hidden, paper.pose_autoencoder.hidden);
    EXPECT_EQ(c.training.batch_size, paper.training.batch_size);
    EXPECT_EQ(c.training.pose_ae_epochs, paper.training.pose_ae_epochs);
    EXPECT_EQ(c.training.pose_ae_learning_rate, paper.training.pose_ae_learning_rate);
    EXPECT_EQ(c.training.seed, paper.training.seed);
  }
  EXPECT_EQ(preset("seq2seq").baseline.hidden, 200);
  EXPECT_EQ(preset("seq2seq").baseline.layers, 2);
  EXPECT_DOUBLE_EQ(preset("seq2seq").baseline.dropout, 0.1);
  EXPECT_EQ(preset("trimodal").baseline.speaker_embedding_dims, 16);
  EXPECT_EQ(preset("joint-embedding").baseline.embedding_dims, 32);
  for (const char* name : {"tiny", "unet-dynamic", "speech2gesture", "demo"})
    EXPECT_EQ(preset(name).family, ModelFamily::MemoryGan) << name;
}

TEST(ModelConfig, BaselineFamilyWithADictionaryIsRefusedNamingTheField) {
  const std::string error = error_of({{"family", "trimodal"}});  // dictionary.enabled defaults to true
  EXPECT_NE(error.find("c.json: dictionary.enabled: must be false for the trimodal family"), std::string::npos) << error;
  EXPECT_EQ(error_of({{"family", "trimodal"}, {"dictionary", {{"enabled", false}}}}), "");
  EXPECT_NE(error_of({{"family", "lstm"}}).find("family: must be one of memory-gan, seq2seq, joint-embedding, trimodal"),
            std::string::npos);
  EXPECT_NE(error_of({{"baseline", {{"text_kernel", 4}}}}).find("baseline.text_kernel: must be odd"), std::string::npos);
  EXPECT_NE(error_of({{"baseline", {{"hiden", 4}}}}).find("baseline.hiden: is not a known setting"), std::string::npos);
}

TEST(ModelConfig, FamilyAndBaselineSizesAreArchitectureButLossWeightsAreNot) {
  ModelConfig c = preset("trimodal");
  const ModelConfig back = parse_model_config(model_config_to_json(c), "round trip");
  EXPECT_EQ(model_config_to_json(back), model_config_to_json(c));
  EXPECT_DOUBLE_EQ(back.baseline.kl_weight, c.baseline.kl_weight);
  EXPECT_EQ(architecture_json(c)["family"], "trimodal");
  ModelConfig other_family = c;
  other_family.family = ModelFamily::JointEmbedding;
  EXPECT_NE(architecture_json(other_family), architecture_json(c));
  ModelConfig other_size = c;
  other_size.baseline.speaker_count += 1;
  EXPECT_NE(architecture_json(other_size), architecture_json(c));
  ModelConfig other_weight = c;
  other_weight.baseline.kl_weight = 1.0;
  EXPECT_EQ(architecture_json(other_weight), architecture_json(c));
}

TEST(ModelConfig, TextFeaturesAreHashedWhenAbsentMiniLmWhenSaidAndPartOfTheArchitecture) {
  EXPECT_EQ(parse_model_config(nlohmann::json::object(), "c.json").text_features, TextFeatures::Hashed);
  const ModelConfig minilm = parse_model_config({{"text_features", "minilm"}}, "c.json");
  EXPECT_EQ(minilm.text_features, TextFeatures::MiniLM);
  EXPECT_EQ(parse_model_config(model_config_to_json(minilm), "c.json").text_features, TextFeatures::MiniLM);
  EXPECT_EQ(model_config_to_json(minilm)["text_features"], "minilm");
  const std::string error = error_of({{"text_features", "word2vec"}});
  EXPECT_NE(error.find("text_features"), std::string::npos) << error;
  EXPECT_NE(error.find("hashed, minilm"), std::string::npos) << error;
  ModelConfig hashed = minilm;
  hashed.text_features = TextFeatures::Hashed;
  EXPECT_NE(architecture_json(hashed), architecture_json(minilm));
  // Only the memory-network generator with its dictionary reads the feature.
  EXPECT_TRUE(reads_text_features(minilm));
  ModelConfig speech2gesture = minilm;
  speech2gesture.dictionary.enabled = false;
  EXPECT_FALSE(reads_text_features(speech2gesture));
}

// tests/fixtures/model_config_writes.json holds what model_config_to_json wrote for each bundled
// config before the reader and writer walked one list of fields (recorded from that build); the
// bundled files are partial (defaults left out), so the written document holds each file.
TEST(ModelConfig, EveryBundledConfigReadsAndWritesAsBeforeTheOneReader) {
  const nlohmann::json before = read_json_file(test::source_dir() / "tests" / "fixtures" / "model_config_writes.json");
  size_t configs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_dir() / "assets" / "configs")) {
    if (entry.path().extension() != ".json") continue;
    const std::string name = entry.path().stem().string();
    const nlohmann::json written = model_config_to_json(read_model_config(entry.path()));
    ASSERT_TRUE(before.contains(name)) << name << ": a new bundled config; add what it writes to the fixture";
    EXPECT_EQ(written.dump(2), before.at(name).dump(2)) << name;
    EXPECT_TRUE(holds(written, read_json_file(entry.path()))) << name;
    EXPECT_EQ(model_config_to_json(parse_model_config(written, name)).dump(), written.dump()) << name;
    ++configs;
  }
  EXPECT_EQ(configs, before.size());
}

TEST(ModelConfig, TheBundledModelStillLoadsWithTheConfigItWasSavedWith) {
  const auto path = test::source_dir() / "assets" / "models" / "demo.safetensors";
  const LoadedCheckpoint loaded = load_checkpoint(path);
  const nlohmann::json saved = nlohmann::json::parse(read_safetensors(path).metadata.at("model_config"));
  EXPECT_TRUE(holds(model_config_to_json(loaded.network->config()), saved));
  EXPECT_EQ(architecture_json(loaded.network->config()), architecture_json(parse_model_config(saved, "saved")));
}

TEST(ModelConfig, AWholeNumberMayBeWrittenWithADecimalPointButAChannelOutOfRangeIsNamedByItsPlace) {
  EXPECT_EQ(parse_model_config(nlohmann::json::parse(R"({"training": {"batch_size": 16.0}})"), "c.json").training.batch_size, 16);
  EXPECT_NE(error_of({{"generator", {{"unet", {{"channels", {32, 0, 64}}}}}}})
                .find("c.json: generator.unet.channels[1]: must lie in [1, 4096], not 0"),
            std::string::npos);
  EXPECT_NE(error_of({{"generator", {{"ast", {{"dropout", 0.95}}}}}}).find("generator.ast.dropout: must lie in [0, 0.9], not 0.95"),
            std::string::npos);
  EXPECT_NE(error_of({{"generator", {{"unet", {{"chanels", {32}}}}}}}).find("generator.unet.chanels: is not a known setting"),
            std::string::npos);
  EXPECT_NE(error_of({{"dictionary", {{"memory_size", "all"}}}}).find("dictionary.memory_size: must be a number of slots or \"dataset\""),
            std::string::npos);
  EXPECT_EQ(parse_model_config({{"dictionary", {{"memory_size", "dataset"}}}}, "c.json").dictionary.memory_size,
            kMemorySizedFromDataset);
}
