#pragma once
// Batch normalisation whose training statistics cover the global batch of a data-parallel run
// (docs/training.md), as PyTorch's SyncBatchNorm does: each rank holds a shard of every batch,
// so the mean and variance of a layer are sums over all ranks, taken through a differentiable
// all-reduce. Without a data-parallel run, or in eval mode, it is torch::nn::BatchNorm1d
// exactly (same parameters, buffers and file names; the same numbers bit for bit).
#include <ostream>
#include <torch/torch.h>

#include "core/model/batch_shards.h"

namespace gesturegen {

// torch::nn::BatchNorm1d's parameters and buffers under its names (weight, bias, running_mean,
// running_var, num_batches_tracked), its defaults (momentum 0.1, eps 1e-5) and, unsynchronised,
// its very computation (torch::nn::functional batch_norm). libtorch does not export what a
// subclass of BatchNorm1dImpl would need, hence a module of its own.
class SyncedBatchNorm1dImpl : public torch::nn::Cloneable<SyncedBatchNorm1dImpl> {
 public:
  explicit SyncedBatchNorm1dImpl(int64_t features);
  void reset() override;
  torch::Tensor forward(const torch::Tensor& input);
  void pretty_print(std::ostream& stream) const override;

  torch::Tensor weight, bias, running_mean, running_var, num_batches_tracked;

 private:
  int64_t features_;
  static constexpr double kMomentum = 0.1, kEps = 1e-5;
};
TORCH_MODULE(SyncedBatchNorm1d);

}  // namespace gesturegen
