// The runtime's MiniLM (core/runtime/minilm_*.h: Eigen, no libtorch) against the libtorch
// encoder and featuriser it replaces in generation (issue #31: every network within 1e-4):
//   - random weights in a small BERT, handed over through ModelWeights' in-memory constructor:
//     embeddings and token states for a padded batch and for a single token;
//   - random weights of the featuriser's width, written as a MiniLM file and read by both
//     loaders: featurise_all (padding, repeats, silence), words_in_context (a phrase cut at
//     max_seq_length), featurise;
//   - the real MiniLM file (skipped where scripts/setup.sh could not fetch it);
//   - what both loaders refuse, in the same words.
// Each comparison prints its largest difference.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

#include "core/common/input_error.h"
#include "core/common/json_file.h"
#include "core/model/minilm_encoder.h"
#include "core/model_files/minilm_file.h"
#include "core/model_files/safetensors.h"
#include "core/runtime/minilm_file.h"
#include "core/text/frame_alignment.h"
#include "test_support/input_error_of.h"
#include "test_support/minilm_weights.h"
#include "test_support/module_weights.h"
#include "test_support/test_paths.h"

using namespace gesturegen;
namespace fs = std::filesystem;

namespace {

constexpr double kTolerance = 1e-4;  // issue #31's, max abs, float32 weights

// The featuriser's width (384) with a vocabulary of its own and two short layers.
const std::vector<std::string> kVocabulary = {"[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]", "the", "so", "you", "see",
                                              "i",     "think", "big",   "hand",  "wave",   "gest", "##ure", "##s",
                                              "a",     "idea",  ",",     ".",     "!",      "here"};

MiniLmConfig featuriser_config() {
  MiniLmConfig c;
  c.vocab_size = int64_t(kVocabulary.size());
  c.layers = 2;
  c.intermediate = 96;
  c.max_positions = 40;
  return c;
}

// Linear weights scaled by their fan-in, so attention is neither flat nor one-hot at any width.
MiniLmEncoder random_encoder(const MiniLmConfig& config, uint64_t seed) {
  torch::manual_seed(seed);
  MiniLmEncoder encoder(config);
  torch::NoGradGuard no_grad;
  for (auto& p : encoder->named_parameters()) {
    const std::string& name = p.key();
    if (name.find("LayerNorm.weight") != std::string::npos) {
      p.value().uniform_(0.5, 1.5);
    } else if (name.find("embeddings") != std::string::npos || p.value().dim() == 1) {
      p.value().uniform_(-0.6, 0.6);
    } else {
      const double bound = 2.0 / std::sqrt(double(p.value().size(1)));
      p.value().uniform_(-bound, bound);
    }
  }
  return encoder;
}

// A batch of sentences padded with `junk` ids: the ids row-major, each sentence's length.
struct Batch {
  std::vector<int64_t> ids, lengths;
  int64_t tokens = 0;
};
Batch padded(const std::vector<std::vector<int64_t>>& sentences, int64_t junk) {
  Batch batch;
  for (const auto& s : sentences) batch.tokens = std::max<int64_t>(batch.tokens, int64_t(s.size()));
  for (const auto& s : sentences) {
    batch.ids.insert(batch.ids.end(), s.begin(), s.end());
    batch.ids.insert(batch.ids.end(), size_t(batch.tokens) - s.size(), junk);
    batch.lengths.push_back(int64_t(s.size()));
  }
  return batch;
}

// The libtorch encoder's pooled embeddings and token states for the same batch.
struct TorchOutputs {
  torch::Tensor embeddings, states;  // B × hidden, B × T × hidden
};
TorchOutputs torch_outputs(MiniLmEncoder encoder, const Batch& batch) {  // a holder: shares the module
  torch::NoGradGuard no_grad;
  const int64_t b = int64_t(batch.lengths.size());
  const torch::Tensor ids = torch::tensor(batch.ids, torch::kInt64).view({b, batch.tokens});
  const torch::Tensor mask =
      (torch::arange(batch.tokens).unsqueeze(0) < torch::tensor(batch.lengths, torch::kInt64).unsqueeze(1)).to(torch::kInt64);
  return {encoder->forward(ids, mask), encoder->token_states(ids, mask)};
}

// Largest |runtime − libtorch| of hidden × columns against columns × hidden (any leading dims).
double max_difference(const runtime::Matrix& runtime_columns, const torch::Tensor& reference) {
  const torch::Tensor r = reference.contiguous().view({-1, runtime_columns.rows()});
  EXPECT_EQ(r.size(0), runtime_columns.cols());
  const torch::Tensor ours = torch::from_blob(const_cast<float*>(runtime_columns.data()),
                                              {runtime_columns.cols(), runtime_columns.rows()}, torch::kFloat32);
  return (ours - r).abs().max().item<double>();
}

double max_difference(const std::vector<TextFeature>& a, const std::vector<TextFeature>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    for (int d = 0; d < kTextFeatureDims; ++d) worst = std::max(worst, double(std::abs(a[i][size_t(d)] - b[i][size_t(d)])));
  return worst;
}

// A MiniLM file of `encoder`'s weights with everything scripts/convert_minilm.py writes.
SafetensorsFile minilm_file_of(MiniLmEncoder& encoder, const std::vector<std::string>& vocabulary, int max_seq_length) {
  SafetensorsFile file;
  for (const auto& p : encoder->named_parameters()) file.tensors[p.key()] = p.value().detach().clone();
  const MiniLmConfig& c = encoder->config();
  const nlohmann::json config = {{"model_type", "bert"},
                                 {"hidden_act", "gelu"},
                                 {"position_embedding_type", "absolute"},
                                 {"vocab_size", c.vocab_size},
                                 {"hidden_size", c.hidden},
                                 {"num_hidden_layers", c.layers},
                                 {"num_attention_heads", c.heads},
                                 {"intermediate_size", c.intermediate},
                                 {"max_position_embeddings", c.max_positions},
                                 {"type_vocab_size", c.type_vocab},
                                 {"layer_norm_eps", c.layer_norm_eps}};
  std::string vocab;
  for (const std::string& piece : vocabulary) vocab += piece + "\n";
  file.metadata = {{"format", kTextEncoderFormat},
                   {"format_version", "1"},
                   {"model", "random BERT (test_runtime_minilm.cpp)"},
                   {"licence", "none"},
                   {"source", "torch::manual_seed"},
                   {"dtype", "float32"},
                   {"pooling", "mean"},
                   {"normalise", "l2"},
                   {"max_seq_length", std::to_string(max_seq_length)},
                   {"max_input_chars_per_word", "100"},
                   {"config", config.dump()},
                   {"tokenizer_config", nlohmann::json{{"do_lower_case", true}}.dump()},
                   {"vocab", vocab}};
  return file;
}

// Both loaders' InputError for one file; they must agree.
std::string refusal_of(const fs::path& path) {
  const std::string torch_message = test::input_error_of([&] { load_minilm_file(path); });
  const std::string runtime_message = test::input_error_of([&] { runtime::load_minilm_file(path); });
  EXPECT_EQ(runtime_message, torch_message);
  return runtime_message;
}

// Segments, sentences and phrases that exercise the featuriser's rules.
const std::vector<std::vector<std::string>> kSegments = {
    {kPadToken, "so", "so", "you", "see", kPadToken},
    {"I", "think", "the", "big", "idea", "here", "is", "a", "hand", "wave", "!"},
    {kPadToken, kPadToken},  // silence: zeros
    {"gestures"},
    {"so", "you", "see"},  // the first one's sentence again: encoded once, shared
    {"The", "BIG", "hand", ",", "the", "big", "wave", "."},
};
const std::vector<std::vector<std::string>> kPhrases = {
    {"so", "you", "see"},
    {"gestures", "wave"},
    // Longer than max_seq_length (16): its last words lose their pieces and give zeros.
    {"i", "think", "the", "big", "idea", "here", "is", "a", "big", "hand", "wave", "gestures", "so", "you", "see", "the", "end"},
    {"hand"},
};

template <typename F>
double seconds_of(F&& run) {
  const auto start = std::chrono::steady_clock::now();
  run();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

TEST(RuntimeMiniLmEncoder, TheTensorListIsTheLibtorchModulesParameters) {
  for (const MiniLmConfig& config : {test::small_minilm_config(), featuriser_config(), MiniLmConfig{}}) {
    MiniLmEncoder encoder(config);
    std::map<std::string, std::vector<int64_t>> parameters;
    for (const auto& p : encoder->named_parameters()) parameters[p.key()] = p.value().sizes().vec();
    EXPECT_EQ(minilm_tensor_shapes(config), parameters);
  }
}

TEST(RuntimeMiniLmEncoder, MatchesLibtorchOnRandomWeightsForAPaddedBatch) {
  MiniLmEncoder reference = random_encoder(test::small_minilm_config(), 7);
  const runtime::MiniLmEncoder encoder(test::small_minilm_config(), test::module_weights(*reference, "random.safetensors"));
  // Lengths 5, 3, 1 and 4 in one batch of 5 tokens, padded with an id that is a real piece.
  const Batch batch = padded({{2, 5, 7, 9, 3}, {2, 4, 3}, {2}, {2, 10, 6, 3}}, 8);
  const TorchOutputs expected = torch_outputs(reference, batch);
  const double embeddings = max_difference(encoder.sentence_embeddings(batch.ids, batch.tokens, batch.lengths), expected.embeddings);
  // Padding's states are zeros in both.
  const double states = max_difference(encoder.token_states(batch.ids, batch.tokens, batch.lengths), expected.states);
  std::cout << "random weights, padded batch: max |runtime - libtorch| embeddings " << embeddings << ", token states " << states
            << "\n";
  EXPECT_LT(embeddings, kTolerance);
  EXPECT_LT(states, kTolerance);
}

TEST(RuntimeMiniLmEncoder, MatchesLibtorchOnASingleToken) {
  MiniLmEncoder reference = random_encoder(test::small_minilm_config(), 3);
  const runtime::MiniLmEncoder encoder(test::small_minilm_config(), test::module_weights(*reference, "random.safetensors"));
  const Batch batch = padded({{6}}, 0);
  const TorchOutputs expected = torch_outputs(reference, batch);
  const runtime::Matrix embedding = encoder.sentence_embeddings(batch.ids, batch.tokens, batch.lengths);
  const double difference = max_difference(embedding, expected.embeddings);
  std::cout << "random weights, one token: max |runtime - libtorch| " << difference << "\n";
  EXPECT_LT(difference, kTolerance);
  EXPECT_NEAR(embedding.norm(), 1.0, 1e-6);
}

TEST(RuntimeMiniLmEncoder, APackedAndAPaddedLayerGiveTheSameRealTokens) {
  // The encoder runs its layers packed (no padding computed); the audio encoders run them padded.
  MiniLmEncoder reference = random_encoder(test::small_minilm_config(), 9);
  const MiniLmConfig c = test::small_minilm_config();
  const auto layer = runtime::TransformerLayer::read_bert(test::module_weights(*reference), "encoder.layer.1", c.hidden,
                                                          c.heads, c.intermediate, c.layer_norm_eps);
  const std::vector<int64_t> lengths = {4, 1, 3};
  torch::manual_seed(4);
  const torch::Tensor values = torch::randn({3 * 4, c.hidden});
  const runtime::Matrix padded_x = Eigen::Map<const runtime::Matrix>(values.data_ptr<float>(), c.hidden, 3 * 4);
  runtime::Matrix packed_x(c.hidden, 8);
  packed_x << padded_x.middleCols(0, 4), padded_x.middleCols(4, 1), padded_x.middleCols(8, 3);
  const runtime::Matrix padded = layer(padded_x, 4, lengths), packed = layer.packed(packed_x, lengths);
  runtime::Matrix real(c.hidden, 8);
  real << padded.middleCols(0, 4), padded.middleCols(4, 1), padded.middleCols(8, 3);
  EXPECT_LT((real - packed).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(RuntimeMiniLmEncoder, RefusesAMissingOrMisshapenTensorNamingTheSourceAndTheTensor) {
  MiniLmEncoder reference = random_encoder(test::small_minilm_config(), 1);
  std::map<std::string, FloatArray> floats;
  for (const auto& p : reference->named_parameters())
    floats[p.key()] = FloatArray{p.value().sizes().vec(), std::vector<float>(size_t(p.value().numel()))};
  auto read = [](std::map<std::string, FloatArray> arrays) {
    return test::input_error_of(
        [&] { runtime::MiniLmEncoder(test::small_minilm_config(), ModelWeights(arrays, {}, {}, "minilm.safetensors")); });
  };
  auto missing = floats;
  missing.erase("encoder.layer.1.attention.self.key.weight");
  EXPECT_EQ(read(missing), "minilm.safetensors: encoder.layer.1.attention.self.key.weight: is missing: the file does not hold "
                           "this network's weights");
  auto misshapen = floats;
  misshapen["embeddings.position_embeddings.weight"] = FloatArray{{9, 8}, std::vector<float>(72)};
  EXPECT_EQ(read(misshapen),
            "minilm.safetensors: embeddings.position_embeddings.weight: has shape [9, 8]; the model config needs [10, 8]");
}

TEST(RuntimeMiniLmFile, BothLoadersRefuseAMissingMisshapenOrUnknownTensorNamingTheFileAndTheTensor) {
  MiniLmEncoder reference = random_encoder(featuriser_config(), 2);
  const SafetensorsFile good = minilm_file_of(reference, kVocabulary, 16);
  const fs::path path = test::scratch_dir("runtime-minilm-bad") / "minilm.safetensors";

  SafetensorsFile missing = good;
  missing.tensors.erase("encoder.layer.1.output.dense.bias");
  write_safetensors(path, missing);
  EXPECT_EQ(refusal_of(path), path.string() + ": header.encoder.layer.1.output.dense.bias: is missing");

  SafetensorsFile misshapen = good;
  misshapen.tensors["encoder.layer.0.intermediate.dense.weight"] = torch::zeros({96, 383});
  write_safetensors(path, misshapen);
  EXPECT_EQ(refusal_of(path), path.string() + ": header.encoder.layer.0.intermediate.dense.weight.shape: is [96, 383] but the "
                                              "model needs [96, 384]");

  SafetensorsFile unknown = good;
  unknown.tensors["pooler.dense.weight"] = torch::zeros({384, 384});
  write_safetensors(path, unknown);
  EXPECT_EQ(refusal_of(path), path.string() + ": header.pooler.dense.weight: is not a tensor of the MiniLM encoder");

  SafetensorsFile narrow = good;
  nlohmann::json config = nlohmann::json::parse(good.metadata.at("config"));
  config["hidden_size"] = 192;
  narrow.metadata["config"] = config.dump();
  write_safetensors(path, narrow);
  EXPECT_EQ(refusal_of(path), path.string() + ": config.hidden_size: is 192; gesturegen's text features are 384-d");

  EXPECT_EQ(refusal_of(path.parent_path() / "absent.safetensors"),
            (path.parent_path() / "absent.safetensors").string() + ": MiniLM weights file does not exist");
}

TEST(RuntimeMiniLmTextFeaturiser, MatchesLibtorchsOnARandomWeightFile) {
  MiniLmEncoder reference = random_encoder(featuriser_config(), 5);
  const fs::path path = test::scratch_dir("runtime-minilm-random") / "minilm.safetensors";
  write_safetensors(path, minilm_file_of(reference, kVocabulary, 16));
  const auto torch_featuriser = make_minilm_featuriser(load_minilm_file(path));
  const runtime::MiniLmFile file = runtime::load_minilm_file(path);
  EXPECT_EQ(file.model, "random BERT (test_runtime_minilm.cpp)");
  EXPECT_EQ(file.tokenizer->settings().max_length, 16);
  const auto featuriser = runtime::make_minilm_featuriser(file);
  EXPECT_STREQ(featuriser->name(), "minilm");

  const std::vector<TextFeature> segments = featuriser->featurise_all(kSegments);
  const double segment_difference = max_difference(segments, torch_featuriser->featurise_all(kSegments));
  for (float v : segments[2]) EXPECT_EQ(v, 0.f);  // silence
  EXPECT_EQ(segments[4], segments[0]);              // the same sentence
  const std::vector<TextFeature> words = featuriser->words_in_context(kPhrases);
  const double word_difference = max_difference(words, torch_featuriser->words_in_context(kPhrases));
  ASSERT_EQ(words.size(), size_t(3 + 2 + 17 + 1));
  // The long phrase's pieces fill max_seq_length by "gestures" (index 16): its last five words have none.
  for (size_t cut = 17; cut < 22; ++cut)
    for (float v : words[cut]) EXPECT_EQ(v, 0.f) << "word " << cut;
  EXPECT_NE(words[16], TextFeature{});
  const double one_difference = max_difference(std::vector<TextFeature>{featuriser->featurise({"gestures"})},
                                               std::vector<TextFeature>{torch_featuriser->featurise({"gestures"})});
  std::cout << "random 384-d weights: max |runtime - libtorch| featurise_all " << segment_difference << ", words_in_context "
            << word_difference << ", featurise " << one_difference << "\n";
  EXPECT_LT(segment_difference, kTolerance);
  EXPECT_LT(word_difference, kTolerance);
  EXPECT_LT(one_difference, kTolerance);
}

TEST(RuntimeMiniLmReal, EmbeddingsAndWordsInContextMatchLibtorchWithin1e4) {
  REQUIRE_MINILM_WEIGHTS(path, "minilm.safetensors");
  const MiniLmFile torch_file = load_minilm_file(*path);
  const auto torch_featuriser = make_minilm_featuriser(torch_file);
  const runtime::MiniLmFile file = runtime::load_minilm_file(*path);
  const auto featuriser = runtime::make_minilm_featuriser(file);
  EXPECT_EQ(file.dtype, torch_file.dtype);
  EXPECT_EQ(file.model, "sentence-transformers/all-MiniLM-L6-v2");

  // Every fixture sentence in one call: batches sorted by length, most rows padded.
  std::vector<std::string> sentences;
  const auto fixture = read_json_file(test::source_dir() / "tests" / "fixtures" / "minilm_reference.json");
  for (const auto& s : fixture["sentences"]) sentences.push_back(s["text"]);
  std::vector<TextFeature> ours, theirs;
  const double runtime_seconds = seconds_of([&] { ours = featuriser->embed(sentences); });
  const double torch_seconds = seconds_of([&] { theirs = torch_featuriser->embed(sentences); });
  const double sentence_difference = max_difference(ours, theirs);

  const std::vector<std::vector<std::string>> phrases = {
      {"so", "you", "see", "the", "big", "idea"}, {"gesticulating", "wildly"}, {"hello"}, {"Café", "naïve", "résumé"}};
  const double word_difference = max_difference(featuriser->words_in_context(phrases), torch_featuriser->words_in_context(phrases));

  // [CLS] alone: a batch of one token.
  const Batch cls = padded({{file.tokenizer->id_of("[CLS]")}}, 0);
  const double token_difference = max_difference(file.encoder->sentence_embeddings(cls.ids, cls.tokens, cls.lengths),
                                                 torch_outputs(torch_file.encoder, cls).embeddings);
  std::cout << "real MiniLM (" << file.dtype << "): max |runtime - libtorch| sentences " << sentence_difference
            << ", words in context " << word_difference << ", one token " << token_difference << "; " << sentences.size()
            << " sentences in " << runtime_seconds << " s (runtime), " << torch_seconds << " s (libtorch)\n";
  EXPECT_LT(sentence_difference, kTolerance);
  EXPECT_LT(word_difference, kTolerance);
  EXPECT_LT(token_difference, kTolerance);
}

TEST(RuntimeMiniLmReal, Float16EmbeddingsMatchLibtorchWithin1e4) {
  REQUIRE_MINILM_WEIGHTS(path, "minilm-f16.safetensors");
  const auto torch_featuriser = make_minilm_featuriser(load_minilm_file(*path));
  const runtime::MiniLmFile file = runtime::load_minilm_file(*path);
  EXPECT_EQ(file.dtype, "float16");
  const std::vector<std::vector<std::string>> segments = {{"so", "you", "see"}, {"I", "think", "the", "garden", "is", "lovely"}, {}};
  const double difference = max_difference(runtime::make_minilm_featuriser(file)->featurise_all(segments),
                                           torch_featuriser->featurise_all(segments));
  std::cout << "real MiniLM (float16, both widened to float32): max |runtime - libtorch| " << difference << "\n";
  EXPECT_LT(difference, kTolerance);
}
