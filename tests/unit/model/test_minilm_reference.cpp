// gesturegen's MiniLM (tokenizer + encoder, core/text and core/model, loaded from the files
// scripts/setup.sh converts) against the reference: tests/fixtures/minilm_reference.json, made
// once with sentence-transformers and its Hugging Face tokenizer by scripts/make_minilm_fixture.py.
//   - token ids: exactly the reference tokenizer's, for every sentence (punctuation, numbers,
//     unknown words, accents, CJK, emoji, controls, special tokens in the text, truncation);
//   - embeddings: cosine ≥ 0.9999 with the float32 weights, ≥ 0.999 with the float16 ones;
//   - the featuriser's batched path gives what one sentence at a time gives.
// Skips, saying why, only where the weights could not be installed (no access to PyPI).
#include <gtest/gtest.h>

#include <fstream>

#include "core/common/json_file.h"
#include "core/model_files/minilm_file.h"
#include "core/model_files/safetensors.h"
#include "core/model_inputs/text_featuriser_choice.h"
#include "core/text/frame_alignment.h"
#include "test_support/input_error_of.h"
#include "test_support/minilm_weights.h"
#include "test_support/test_paths.h"

using namespace gesturegen;
namespace fs = std::filesystem;

namespace {

const nlohmann::json& fixture() {
  static const nlohmann::json j = read_json_file(test::source_dir() / "tests" / "fixtures" / "minilm_reference.json");
  return j;
}

double cosine(const torch::Tensor& a, const std::vector<float>& b) {
  const torch::Tensor r = torch::tensor(b);
  return (a.to(torch::kFloat64) * r.to(torch::kFloat64)).sum().item<double>() /
         (a.to(torch::kFloat64).norm().item<double>() * r.to(torch::kFloat64).norm().item<double>());
}

// Smallest cosine to the reference over every fixture sentence that has an embedding.
double worst_cosine(MiniLmFile file) {  // by value: forward() is not const
  torch::NoGradGuard no_grad;
  double worst = 1;
  for (const auto& s : fixture()["sentences"]) {
    if (!s.contains("embedding")) continue;
    const std::vector<int64_t> ids = file.tokenizer->encode(s["text"].get<std::string>());
    const torch::Tensor t = torch::tensor(ids).unsqueeze(0);
    const torch::Tensor embedding = file.encoder->forward(t, torch::ones_like(t))[0];
    const double c = cosine(embedding, s["embedding"].get<std::vector<float>>());
    EXPECT_GE(c, file.dtype == "float16" ? 0.999 : 0.9999) << s["text"];
    worst = std::min(worst, c);
  }
  return worst;
}

}  // namespace

TEST(MiniLmReference, TokenIdsAreTheReferenceTokenizersForEverySentence) {
  REQUIRE_MINILM_WEIGHTS(path, "minilm.safetensors");
  const MiniLmFile file = load_minilm_file(*path);
  int checked = 0;
  for (const auto& s : fixture()["sentences"]) {
    const std::string text = s["text"];
    EXPECT_EQ(file.tokenizer->encode(text), s["ids"].get<std::vector<int64_t>>()) << "sentence: " << nlohmann::json(text).dump();
    ++checked;
  }
  EXPECT_GE(checked, 20);
  EXPECT_EQ(file.tokenizer->settings().max_length, fixture()["max_seq_length"].get<int>());
}

TEST(MiniLmReference, Float32EmbeddingsMatchSentenceTransformersWithinCosine0_9999) {
  REQUIRE_MINILM_WEIGHTS(path, "minilm.safetensors");
  const MiniLmFile file = load_minilm_file(*path);
  EXPECT_EQ(file.dtype, "float32");
  EXPECT_EQ(file.model, "sentence-transformers/all-MiniLM-L6-v2");
  EXPECT_EQ(file.licence, "Apache-2.0");
  std::cout << "float32: worst cosine to sentence-transformers " << std::setprecision(9) << worst_cosine(file) << "\n";
}

TEST(MiniLmReference, Float16EmbeddingsMatchWithinCosine0_999) {
  REQUIRE_MINILM_WEIGHTS(path, "minilm-f16.safetensors");
  const MiniLmFile file = load_minilm_file(*path);
  EXPECT_EQ(file.dtype, "float16");
  std::cout << "float16: worst cosine to sentence-transformers " << std::setprecision(9) << worst_cosine(file) << "\n";
}

TEST(MiniLmReference, TheConvertersFileLoadsAndAnUnknownMetadataKeyIsRefused) {
  REQUIRE_MINILM_WEIGHTS(path, "minilm.safetensors");
  SafetensorsFile file = read_safetensors(*path);
  file.metadata["poolnig"] = "mean";
  const auto misspelt = test::scratch_dir("minilm-unknown-key") / "minilm.safetensors";
  write_safetensors(misspelt, file);
  EXPECT_EQ(test::input_error_of([&] { load_minilm_file(misspelt); }),
            misspelt.string() + ": __metadata__.poolnig: is not a known setting");
  file.metadata.erase("poolnig");
  write_safetensors(misspelt, file);  // every key convert_minilm.py writes
  EXPECT_EQ(load_minilm_file(misspelt).model, "sentence-transformers/all-MiniLM-L6-v2");
}

TEST(MiniLmReference, BatchedFeaturesEqualOneSentenceAtATimeAndSilenceIsZero) {
  REQUIRE_MINILM_WEIGHTS(path, "minilm.safetensors");
  const MiniLmFile file = load_minilm_file(*path);
  const auto featuriser = make_minilm_featuriser(file);
  std::vector<std::string> sentences;
  for (const auto& s : fixture()["sentences"])
    if (s.contains("embedding") && !s["text"].get<std::string>().empty()) sentences.push_back(s["text"]);
  sentences.push_back(sentences.front());  // a repeat is encoded once and shared
  sentences.push_back("");
  const std::vector<TextFeature> batched = featuriser->embed(sentences);
  for (size_t i = 0; i + 1 < sentences.size(); ++i) {
    const TextFeature one = featuriser->embed({sentences[i]}).front();
    for (int d = 0; d < kTextFeatureDims; ++d) ASSERT_NEAR(batched[i][d], one[d], 1e-5) << sentences[i];
  }
  for (float v : batched.back()) EXPECT_EQ(v, 0.f);
  // A segment's frames: the sentence of its words, so its feature is that sentence's embedding.
  const std::vector<std::string> frames = {kPadToken, "so", "so", "you", "see", kPadToken};
  const TextFeature segment = featuriser->featurise(frames), sentence = featuriser->embed({"so you see"}).front();
  for (int d = 0; d < kTextFeatureDims; ++d) EXPECT_EQ(segment[d], sentence[d]);
}

TEST(MiniLmReference, TheFeaturiserForAModelIsSharedAndNamed) {
  REQUIRE_MINILM_WEIGHTS(path, "minilm.safetensors");
  const auto a = text_featuriser_for(TextFeatures::MiniLM, "test");
  const auto b = text_featuriser_for(TextFeatures::MiniLM, "test");
  EXPECT_EQ(a.get(), b.get());  // loaded once per process
  EXPECT_STREQ(a->name(), "minilm");
  EXPECT_STREQ(text_featuriser_for(TextFeatures::Hashed, "test")->name(), "hashed");
}
