// The MiniLM encoder's forward pass against an independent, loop-by-loop double-precision BERT
// written here from the published architecture (post-LayerNorm blocks, erf GELU, masked mean
// pooling, L2 normalisation), on a small random configuration; plus its parameter names (the
// Hugging Face ones the weights load by) and what padding may not change. The real weights
// against sentence-transformers: test_minilm_reference.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "core/common/input_error.h"
#include "core/model/minilm_encoder.h"
#include "test_support/minilm_weights.h"

using namespace gesturegen;

namespace {

MiniLmEncoder random_encoder(uint64_t seed) {
  torch::manual_seed(seed);
  MiniLmEncoder encoder(test::small_minilm_config());
  torch::NoGradGuard no_grad;
  for (auto& p : encoder->named_parameters()) {
    if (p.key().find("LayerNorm.weight") != std::string::npos) {
      p.value().uniform_(0.5, 1.5);
    } else {
      p.value().uniform_(-0.6, 0.6);
    }
  }
  return encoder;
}

using Matrix = std::vector<std::vector<double>>;

Matrix matrix(const torch::Tensor& t) {
  const torch::Tensor d = t.to(torch::kFloat64).contiguous();
  Matrix m(size_t(d.size(0)), std::vector<double>(size_t(d.dim() > 1 ? d.size(1) : 1)));
  for (size_t i = 0; i < m.size(); ++i)
    for (size_t j = 0; j < m[i].size(); ++j) m[i][j] = d.dim() > 1 ? d[int64_t(i)][int64_t(j)].item<double>() : d[int64_t(i)].item<double>();
  return m;
}

// y = W x + b with W out × in (as torch stores it).
std::vector<double> affine(const Matrix& w, const Matrix& b, const std::vector<double>& x) {
  std::vector<double> y(w.size());
  for (size_t o = 0; o < w.size(); ++o) {
    y[o] = b[o][0];
    for (size_t i = 0; i < x.size(); ++i) y[o] += w[o][i] * x[i];
  }
  return y;
}

std::vector<double> layer_norm(std::vector<double> x, const Matrix& g, const Matrix& b, double eps) {
  double mean = 0, var = 0;
  for (double v : x) mean += v;
  mean /= double(x.size());
  for (double v : x) var += (v - mean) * (v - mean);
  var /= double(x.size());
  for (size_t i = 0; i < x.size(); ++i) x[i] = (x[i] - mean) / std::sqrt(var + eps) * g[i][0] + b[i][0];
  return x;
}

// One sentence (its real tokens only, no padding) through the published BERT + mean pooling.
std::vector<double> naive_sentence_embedding(MiniLmEncoder& encoder, const std::vector<int64_t>& ids) {
  const MiniLmConfig c = encoder->config();
  std::map<std::string, Matrix> p;
  for (auto& item : encoder->named_parameters()) p[item.key()] = matrix(item.value());
  const size_t t_count = ids.size(), h = size_t(c.hidden), heads = size_t(c.heads), d = h / heads;
  std::vector<std::vector<double>> x(t_count, std::vector<double>(h));
  for (size_t t = 0; t < t_count; ++t) {
    for (size_t k = 0; k < h; ++k)
      x[t][k] = p["embeddings.word_embeddings.weight"][size_t(ids[t])][k] + p["embeddings.position_embeddings.weight"][t][k] +
                p["embeddings.token_type_embeddings.weight"][0][k];
    x[t] = layer_norm(x[t], p["embeddings.LayerNorm.weight"], p["embeddings.LayerNorm.bias"], c.layer_norm_eps);
  }
  for (int64_t l = 0; l < c.layers; ++l) {
    const std::string n = "encoder.layer." + std::to_string(l) + ".";
    auto lin = [&](const std::string& name, const std::vector<double>& in) { return affine(p[n + name + ".weight"], p[n + name + ".bias"], in); };
    std::vector<std::vector<double>> q, k, v, out(t_count);
    for (size_t t = 0; t < t_count; ++t) {
      q.push_back(lin("attention.self.query", x[t]));
      k.push_back(lin("attention.self.key", x[t]));
      v.push_back(lin("attention.self.value", x[t]));
    }
    for (size_t t = 0; t < t_count; ++t) {
      std::vector<double> context(h, 0.0);
      for (size_t head = 0; head < heads; ++head) {
        std::vector<double> score(t_count);
        double top = -1e300, total = 0;
        for (size_t s = 0; s < t_count; ++s) {
          score[s] = 0;
          for (size_t j = 0; j < d; ++j) score[s] += q[t][head * d + j] * k[s][head * d + j];
          score[s] /= std::sqrt(double(d));
          top = std::max(top, score[s]);
        }
        for (double& s : score) total += (s = std::exp(s - top));
        for (size_t s = 0; s < t_count; ++s)
          for (size_t j = 0; j < d; ++j) context[head * d + j] += score[s] / total * v[s][head * d + j];
      }
      std::vector<double> attended = lin("attention.output.dense", context);
      for (size_t j = 0; j < h; ++j) attended[j] += x[t][j];
      attended = layer_norm(attended, p[n + "attention.output.LayerNorm.weight"], p[n + "attention.output.LayerNorm.bias"], c.layer_norm_eps);
      std::vector<double> inner = lin("intermediate.dense", attended);
      for (double& u : inner) u = 0.5 * u * (1 + std::erf(u / std::sqrt(2.0)));
      std::vector<double> y = lin("output.dense", inner);
      for (size_t j = 0; j < h; ++j) y[j] += attended[j];
      out[t] = layer_norm(y, p[n + "output.LayerNorm.weight"], p[n + "output.LayerNorm.bias"], c.layer_norm_eps);
    }
    x = out;
  }
  std::vector<double> mean(h, 0.0);
  for (const auto& row : x)
    for (size_t j = 0; j < h; ++j) mean[j] += row[j] / double(t_count);
  double length = 0;
  for (double m : mean) length += m * m;
  for (double& m : mean) m /= std::sqrt(length);
  return mean;
}

}  // namespace

TEST(MiniLmEncoder, MatchesAnIndependentLoopByLoopBertOnAPaddedBatch) {
  MiniLmEncoder encoder = random_encoder(11);
  const std::vector<std::vector<int64_t>> sentences = {{2, 5, 7, 9, 3}, {2, 4, 3}};
  torch::Tensor ids = torch::zeros({2, 5}, torch::kInt64), mask = torch::zeros({2, 5}, torch::kInt64);
  for (size_t s = 0; s < sentences.size(); ++s)
    for (size_t t = 0; t < sentences[s].size(); ++t) ids[int64_t(s)][int64_t(t)] = sentences[s][t], mask[int64_t(s)][int64_t(t)] = 1;
  torch::NoGradGuard no_grad;
  const torch::Tensor out = encoder->forward(ids, mask);
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{2, 8}));
  for (size_t s = 0; s < sentences.size(); ++s) {
    const std::vector<double> expected = naive_sentence_embedding(encoder, sentences[s]);
    for (size_t j = 0; j < expected.size(); ++j)
      EXPECT_NEAR(out[int64_t(s)][int64_t(j)].item<double>(), expected[j], 2e-5) << "sentence " << s << " dim " << j;
  }
  EXPECT_NEAR(out.norm(2, 1)[1].item<double>(), 1.0, 1e-6);
}

TEST(MiniLmEncoder, PaddingTokensChangeNothing) {
  MiniLmEncoder encoder = random_encoder(5);
  torch::NoGradGuard no_grad;
  const torch::Tensor alone = encoder->forward(torch::tensor({{2, 6, 3}}, torch::kInt64), torch::ones({1, 3}, torch::kInt64));
  // The same sentence padded with two different junk ids: identical embeddings.
  const torch::Tensor mask = torch::tensor({{1, 1, 1, 0, 0}, {1, 1, 1, 0, 0}}, torch::kInt64);
  const torch::Tensor padded = encoder->forward(torch::tensor({{2, 6, 3, 0, 0}, {2, 6, 3, 9, 8}}, torch::kInt64), mask);
  EXPECT_LT((padded[0] - alone[0]).abs().max().item<double>(), 1e-6);
  EXPECT_LT((padded[1] - alone[0]).abs().max().item<double>(), 1e-6);
}

TEST(MiniLmEncoder, ParametersCarryTheHuggingFaceNames) {
  MiniLmEncoder encoder(test::small_minilm_config());
  std::set<std::string> names;
  for (const auto& item : encoder->named_parameters()) names.insert(item.key());
  for (const char* name : {"embeddings.word_embeddings.weight", "embeddings.position_embeddings.weight",
                           "embeddings.token_type_embeddings.weight", "embeddings.LayerNorm.weight",
                           "encoder.layer.0.attention.self.query.weight", "encoder.layer.1.attention.self.value.bias",
                           "encoder.layer.1.attention.output.dense.weight", "encoder.layer.1.attention.output.LayerNorm.bias",
                           "encoder.layer.0.intermediate.dense.weight", "encoder.layer.1.output.dense.bias",
                           "encoder.layer.1.output.LayerNorm.weight"})
    EXPECT_TRUE(names.count(name)) << name;
  EXPECT_EQ(names.size(), size_t(5 + 16 * 2));  // 5 embedding tensors, 16 per layer
}

TEST(MiniLmEncoder, ConfigRefusesWhatTheForwardPassDoesNotImplement) {
  const nlohmann::json good = {{"model_type", "bert"}, {"hidden_act", "gelu"}, {"hidden_size", 384},
                               {"num_attention_heads", 12}, {"num_hidden_layers", 6}, {"intermediate_size", 1536}};
  EXPECT_EQ(MiniLmConfig::from_json(good, "config.json").layers, 6);
  nlohmann::json relu = good;
  relu["hidden_act"] = "relu";
  EXPECT_THROW(MiniLmConfig::from_json(relu, "config.json"), InputError);
  nlohmann::json heads = good;
  heads["num_attention_heads"] = 7;
  EXPECT_THROW(MiniLmConfig::from_json(heads, "config.json"), InputError);
}
