#include "core/model/synced_batch_norm.h"

namespace gesturegen {

SyncedBatchNorm1dImpl::SyncedBatchNorm1dImpl(int64_t features) : features_(features) { reset(); }

void SyncedBatchNorm1dImpl::reset() {
  weight = register_parameter("weight", torch::ones({features_}));
  bias = register_parameter("bias", torch::zeros({features_}));
  running_mean = register_buffer("running_mean", torch::zeros({features_}));
  running_var = register_buffer("running_var", torch::ones({features_}));
  num_batches_tracked = register_buffer("num_batches_tracked", torch::tensor(0, torch::dtype(torch::kLong)));
}

void SyncedBatchNorm1dImpl::pretty_print(std::ostream& stream) const {
  stream << "gesturegen::SyncedBatchNorm1d(" << features_ << ")";
}

torch::Tensor SyncedBatchNorm1dImpl::forward(const torch::Tensor& input) {
  TORCH_CHECK(input.dim() == 2 || input.dim() == 3, "SyncedBatchNorm1d: expected 2-D or 3-D input (got ", input.dim(), "-D)");
  BatchShards* shards = batch_shards();
  if (!is_training() || shards == nullptr) {
    // What torch::nn::BatchNorm1d does, step for step.
    if (is_training()) num_batches_tracked += 1;
    return torch::nn::functional::detail::batch_norm(input, running_mean, running_var, weight, bias, is_training(),
                                                     kMomentum, kEps);
  }
  // N × C or N × C × L: statistics per channel over every other axis, on every rank.
  const std::vector<int64_t> axes = input.dim() == 3 ? std::vector<int64_t>{0, 2} : std::vector<int64_t>{0};
  auto per_channel = [&](const torch::Tensor& t) { return input.dim() == 3 ? t.view({1, features_, 1}) : t.view({1, features_}); };
  // Every rank holds an equal shard (the trainer refuses a batch that does not divide).
  const double n = double(input.numel() / features_) * shards->ranks();
  // One exchange per pass: Σx and Σx² together. Summed in float64, E[x²] − E[x]² keeps the
  // variance as accurate as one process's two-pass float32 one.
  const torch::Tensor x = input.to(torch::kFloat64);
  const torch::Tensor sums = sum_over_ranks(torch::cat({x.sum(axes), x.pow(2).sum(axes)}), *shards);
  const torch::Tensor mean64 = sums.narrow(0, 0, features_) / n;
  const torch::Tensor variance64 = (sums.narrow(0, features_, features_) / n - mean64.pow(2)).clamp_min(0);
  const torch::Tensor mean = mean64.to(input.scalar_type()), variance = variance64.to(input.scalar_type());
  const torch::Tensor centred = input - per_channel(mean);
  {
    torch::NoGradGuard no_grad;
    num_batches_tracked += 1;
    running_mean.mul_(1 - kMomentum).add_(mean.detach(), kMomentum);
    // The running variance is the unbiased one, as in torch::batch_norm.
    running_var.mul_(1 - kMomentum).add_(variance.detach() * (n / std::max(n - 1, 1.0)), kMomentum);
  }
  return centred * per_channel(torch::rsqrt(variance + kEps)) * per_channel(weight) + per_channel(bias);
}

}  // namespace gesturegen
