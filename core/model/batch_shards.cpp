#include "core/model/batch_shards.h"

namespace gesturegen {

namespace {

BatchShards* g_batch_shards = nullptr;

// The all-reduce as an autograd node: every rank's output is the sum of every rank's input,
// so the gradient reaching one rank's input is the sum of every rank's output gradient.
struct SumOverRanks : torch::autograd::Function<SumOverRanks> {
  static torch::Tensor forward(torch::autograd::AutogradContext* context, const torch::Tensor& local,
                               BatchShards* shards) {
    context->saved_data["shards"] = reinterpret_cast<int64_t>(shards);
    torch::Tensor total = local.clone();
    shards->sum_in_place(total);
    return total;
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* context,
                                                 torch::autograd::variable_list gradients) {
    auto* shards = reinterpret_cast<BatchShards*>(context->saved_data["shards"].toInt());
    torch::Tensor total = gradients[0].contiguous().clone();
    shards->sum_in_place(total);
    return {total, torch::Tensor()};
  }
};

}  // namespace

BatchShards* batch_shards() { return g_batch_shards; }

BatchShardsScope::BatchShardsScope(BatchShards* shards) : previous_(g_batch_shards) { g_batch_shards = shards; }
BatchShardsScope::~BatchShardsScope() { g_batch_shards = previous_; }

torch::Tensor sum_over_ranks(const torch::Tensor& local, BatchShards& shards) {
  return SumOverRanks::apply(local, &shards);
}

}  // namespace gesturegen
