// Random draws inside the networks belong to rows of the global batch, not to ranks: rank R of 2,
// seeded as a one-process run is, gets exactly that run's numbers for its rows (batch_draws.h).
// The GRU and transformer run with those draws compute what torch's modules compute.
#include <gtest/gtest.h>

#include <functional>

#include "core/model/batch_draws.h"
#include "core/model/batch_dropout_layers.h"
#include "core/model/batch_shards.h"

using namespace gesturegen;

namespace {

// One process playing rank `r` of 2; nothing here may need the other rank.
class RankOfTwo : public BatchShards {
 public:
  explicit RankOfTwo(int r) : rank_(r) {}
  void sum_in_place(torch::Tensor&) override { ADD_FAILURE() << "a random draw must not need the other rank"; }
  int ranks() const override { return 2; }
  int rank() const override { return rank_; }

 private:
  int rank_;
};

// run(x) over the whole batch in one process, against run(rows) as rank 0 and rank 1, each
// starting from the same seed (as the trainer keeps every rank's generator).
void expect_rank_independent(const torch::Tensor& x, int64_t batch_dim,
                             const std::function<torch::Tensor(const torch::Tensor&)>& run) {
  torch::manual_seed(11);
  const torch::Tensor whole = run(x);
  const int64_t half = x.size(batch_dim) / 2;
  torch::Tensor parts[2];
  for (int r = 0; r < 2; ++r) {
    RankOfTwo shards(r);
    const BatchShardsScope scope(&shards);
    torch::manual_seed(11);
    parts[r] = run(x.narrow(batch_dim, r * half, half));
  }
  const torch::Tensor joined = torch::cat({parts[0], parts[1]}, batch_dim);
  ASSERT_EQ(joined.sizes(), whole.sizes());
  EXPECT_LE((joined - whole).abs().max().item<double>(), 1e-6);
}

double max_difference(const torch::Tensor& a, const torch::Tensor& b) { return (a - b).abs().max().item<double>(); }

}  // namespace

TEST(BatchDraws, DropoutIsTorchsInvertedDropout) {
  torch::manual_seed(2);
  const torch::Tensor x = torch::rand({400, 50}) + 1.0;  // no zeros of its own
  const torch::Tensor y = batch_dropout(x, 0.3, true);
  const torch::Tensor dropped = y.eq(0);
  EXPECT_NEAR(dropped.to(torch::kFloat64).mean().item<double>(), 0.3, 0.01);
  EXPECT_LE(max_difference(y.masked_select(~dropped), x.masked_select(~dropped) / 0.7), 1e-6);
  EXPECT_TRUE(torch::equal(batch_dropout(x, 0.3, false), x));
  EXPECT_TRUE(torch::equal(batch_dropout(x, 0.0, true), x));
  EXPECT_TRUE(batch_dropout(x, 1.0, true).eq(0).all().item<bool>());
}

TEST(BatchDraws, EachRowGetsTheNumbersOfTheGlobalBatch) {
  const torch::Tensor x = torch::rand({6, 4, 7}) + 1.0;
  expect_rank_independent(x, 0, [](const torch::Tensor& t) { return batch_dropout(t, 0.5, true, 0); });
  expect_rank_independent(x, 1, [](const torch::Tensor& t) { return batch_dropout(t, 0.5, true, 1); });
  expect_rank_independent(x, 0, [](const torch::Tensor& t) { return batch_randn_like(t, 0); });
  // The rank's generator advances by the whole batch's draws: the next draw agrees too.
  expect_rank_independent(x, 0, [](const torch::Tensor& t) {
    batch_randn_like(t, 0);
    return batch_dropout(t, 0.5, true, 0);
  });
}

TEST(BatchDraws, DropoutModuleKeepsTorchsNamesAndModes) {
  torch::nn::Sequential stack(torch::nn::Linear(3, 4), BatchDropout(0.5), torch::nn::Linear(4, 2));
  std::vector<std::string> names;
  for (const auto& item : stack->named_parameters()) names.push_back(item.key());
  EXPECT_EQ(names, (std::vector<std::string>{"0.weight", "0.bias", "2.weight", "2.bias"}));
  const torch::Tensor x = torch::rand({8, 3});
  stack->eval();
  const torch::Tensor a = stack->forward(x), b = stack->forward(x);
  EXPECT_TRUE(torch::equal(a, b));  // eval mode drops nothing
}

TEST(BatchDropoutLayers, GruComputesWhatTorchsGruComputes) {
  for (bool bidirectional : {false, true}) {
    for (bool batch_first : {false, true}) {
      torch::manual_seed(4);
      // A dropout too small to drop anything in these few elements (the seed fixes it): the
      // layer-by-layer path must give the module's own eval-mode numbers.
      torch::nn::GRU gru(torch::nn::GRUOptions(5, 6).num_layers(3).dropout(1e-9).bidirectional(bidirectional).batch_first(batch_first));
      const int64_t directions = bidirectional ? 2 : 1;
      const torch::Tensor x = batch_first ? torch::randn({4, 7, 5}) : torch::randn({7, 4, 5});
      const torch::Tensor h0 = torch::randn({3 * directions, 4, 6});
      gru->eval();
      auto [expected, expected_state] = gru->forward(x, h0);
      auto [expected_zero_start, unused] = gru->forward(x);
      gru->train();
      auto [output, state] = gru_with_batch_dropout(gru, x, h0);
      EXPECT_LE(max_difference(output, expected), 1e-5);
      EXPECT_LE(max_difference(state, expected_state), 1e-5);
      EXPECT_LE(max_difference(std::get<0>(gru_with_batch_dropout(gru, x)), expected_zero_start), 1e-5);
    }
  }
}

TEST(BatchDropoutLayers, GruDropoutFollowsTheRowsNotTheRanks) {
  torch::manual_seed(5);
  torch::nn::GRU gru(torch::nn::GRUOptions(5, 6).num_layers(2).dropout(0.4).bidirectional(true).batch_first(true));
  gru->train();
  const torch::Tensor x = torch::randn({4, 7, 5});
  torch::manual_seed(9);
  const torch::Tensor dropped = std::get<0>(gru_with_batch_dropout(gru, x));
  gru->eval();
  EXPECT_GT(max_difference(dropped, std::get<0>(gru->forward(x))), 1e-3);  // the dropout acts
  gru->train();
  expect_rank_independent(x, 0, [&](const torch::Tensor& t) { return std::get<0>(gru_with_batch_dropout(gru, t)); });
}

TEST(BatchDropoutLayers, TransformerComputesWhatTorchsEncoderComputes) {
  torch::manual_seed(6);
  for (auto activation : {torch::nn::activation_t(torch::kGELU),
                          torch::nn::activation_t(torch::kReLU)}) {
    torch::nn::TransformerEncoder encoder(torch::nn::TransformerEncoderOptions(
        torch::nn::TransformerEncoderLayerOptions(8, 2).dim_feedforward(16).dropout(0.0).activation(activation), 2));
    const torch::Tensor x = torch::randn({9, 4, 8});  // S × N × E
    encoder->eval();
    const torch::Tensor expected = encoder->forward(x);
    encoder->train();  // with no dropout, training mode computes the same numbers by hand
    EXPECT_LE(max_difference(transformer_with_batch_dropout(encoder, x), expected), 1e-5);
  }
}

TEST(BatchDropoutLayers, TransformerDropoutFollowsTheRowsNotTheRanks) {
  torch::manual_seed(7);
  torch::nn::TransformerEncoder encoder(torch::nn::TransformerEncoderOptions(
      torch::nn::TransformerEncoderLayerOptions(8, 2).dim_feedforward(16).dropout(0.3).activation(torch::kGELU), 2));
  const torch::Tensor x = torch::randn({9, 4, 8});
  encoder->eval();
  const torch::Tensor clean = encoder->forward(x);
  encoder->train();
  EXPECT_GT(max_difference(transformer_with_batch_dropout(encoder, x), clean), 1e-3);
  expect_rank_independent(x, 1, [&](const torch::Tensor& t) { return transformer_with_batch_dropout(encoder, t); });
}
