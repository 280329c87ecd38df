// SyncedBatchNorm1d against torch::nn::BatchNorm1d: alone it is that module bit for bit; as two
// ranks (two threads, each with half the batch, summing through a shared rendezvous) its outputs,
// input gradients, summed parameter gradients and running statistics are the whole batch's.
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <thread>

#include "core/model/synced_batch_norm.h"

using namespace gesturegen;

namespace {

// Two threads playing two ranks: each call returns the sum of both threads' tensors.
class TwoThreadSum : public BatchShards {
 public:
  void sum_in_place(torch::Tensor& tensor) override {
    std::unique_lock<std::mutex> lock(mutex_);
    const int64_t generation = generation_;
    if (arrived_ == 0) pending_ = tensor.clone(); else pending_ += tensor;
    if (++arrived_ == 2) {
      result_ = pending_;
      arrived_ = 0, ++generation_;
      changed_.notify_all();
    } else {
      changed_.wait(lock, [&] { return generation_ != generation; });
    }
    tensor.copy_(result_);
  }
  int ranks() const override { return 2; }
  int rank() const override { return rank_of_this_thread; }
  static thread_local int rank_of_this_thread;

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  int arrived_ = 0;
  int64_t generation_ = 0;
  torch::Tensor pending_, result_;
};
thread_local int TwoThreadSum::rank_of_this_thread = 0;

void expect_near(const torch::Tensor& a, const torch::Tensor& b, double tolerance, const char* what) {
  ASSERT_EQ(a.sizes(), b.sizes()) << what;
  EXPECT_LE((a - b).abs().max().item<double>(), tolerance) << what;
}

void check_two_ranks_match_the_whole_batch(std::vector<int64_t> shape) {
  torch::manual_seed(3);
  const int64_t channels = shape[1];
  const torch::Tensor x = torch::randn(shape) * 2 + 0.5;
  const torch::Tensor readout = torch::randn(shape);  // makes the loss depend on every output
  torch::nn::BatchNorm1d reference(channels);
  reference->train();
  const torch::Tensor x_whole = x.clone().requires_grad_(true);
  const torch::Tensor y_whole = reference->forward(x_whole);
  (y_whole * readout).sum().backward();

  TwoThreadSum sum;
  const BatchShardsScope scope(&sum);
  SyncedBatchNorm1d ranks[2] = {SyncedBatchNorm1d(channels), SyncedBatchNorm1d(channels)};
  torch::Tensor y[2], x_grad[2];
  const int64_t half = shape[0] / 2;
  auto run = [&](int r) {
    TwoThreadSum::rank_of_this_thread = r;
    ranks[r]->train();
    torch::Tensor x_r = x.narrow(0, r * half, half).clone().requires_grad_(true);
    y[r] = ranks[r]->forward(x_r);
    (y[r] * readout.narrow(0, r * half, half)).sum().backward();
    x_grad[r] = x_r.grad();
  };
  std::thread other(run, 1);
  run(0);
  other.join();

  expect_near(torch::cat({y[0], y[1]}).detach(), y_whole.detach(), 1e-5, "outputs");
  expect_near(torch::cat({x_grad[0], x_grad[1]}), x_whole.grad(), 1e-5, "input gradients");
  // Each rank's parameter gradient is its shard's share; their sum is the whole batch's.
  expect_near(ranks[0]->weight.grad() + ranks[1]->weight.grad(), reference->weight.grad(), 1e-4, "weight gradient");
  expect_near(ranks[0]->bias.grad() + ranks[1]->bias.grad(), reference->bias.grad(), 1e-4, "bias gradient");
  for (auto& rank : ranks) {
    expect_near(rank->running_mean, reference->running_mean, 1e-6, "running mean");
    expect_near(rank->running_var, reference->running_var, 1e-5, "running variance");
    EXPECT_EQ(rank->num_batches_tracked.item<int64_t>(), 1);
  }
}

}  // namespace

TEST(SyncedBatchNorm, AloneItIsTorchBatchNormBitForBit) {
  torch::manual_seed(1);
  const torch::Tensor x = torch::randn({6, 4, 9});
  torch::nn::BatchNorm1d reference(4);
  SyncedBatchNorm1d synced(4);
  for (int step = 0; step < 3; ++step) {
    EXPECT_TRUE(torch::equal(synced->forward(x * (step + 1)), reference->forward(x * (step + 1))));
  }
  EXPECT_TRUE(torch::equal(synced->running_mean, reference->running_mean));
  EXPECT_TRUE(torch::equal(synced->running_var, reference->running_var));
  EXPECT_EQ(synced->num_batches_tracked.item<int64_t>(), reference->num_batches_tracked.item<int64_t>());
  synced->eval(), reference->eval();
  EXPECT_TRUE(torch::equal(synced->forward(x), reference->forward(x)));
  // The same tensors under the same names: model files load into either.
  std::vector<std::string> a, b;
  for (const auto& item : synced->named_parameters()) a.push_back(item.key());
  for (const auto& item : synced->named_buffers()) a.push_back(item.key());
  for (const auto& item : reference->named_parameters()) b.push_back(item.key());
  for (const auto& item : reference->named_buffers()) b.push_back(item.key());
  EXPECT_EQ(a, b);
}

TEST(SyncedBatchNorm, TwoRanksOfSequencesMatchTheWholeBatch) { check_two_ranks_match_the_whole_batch({8, 5, 7}); }

TEST(SyncedBatchNorm, TwoRanksOfVectorsMatchTheWholeBatch) { check_two_ranks_match_the_whole_batch({6, 5}); }

TEST(SyncedBatchNorm, EvalModeNeverCallsTheRanks) {
  struct Refusing : BatchShards {
    void sum_in_place(torch::Tensor&) override { FAIL() << "eval mode must not exchange statistics"; }
    int ranks() const override { return 2; }
    int rank() const override { return 0; }
  } refusing;
  const BatchShardsScope scope(&refusing);
  SyncedBatchNorm1d synced(3);
  synced->eval();
  EXPECT_EQ(synced->forward(torch::ones({2, 3, 4})).sizes(), (std::vector<int64_t>{2, 3, 4}));
}
