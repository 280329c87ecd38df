#pragma once
// Where this process's rows sit in a data-parallel run's global batch (docs/training.md): rank R
// of W holds the R-th of W equal, contiguous shards of every batch. The layers that must see the
// global batch ask for it here: SyncedBatchNorm1d sums its statistics over the ranks, and
// batch_draws.h draws its random numbers for the global batch and keeps this rank's rows, so
// that a run's numbers do not depend on how many ranks made it. Outside data-parallel
// training there is none, and the layers behave as their torch counterparts.
#include <torch/torch.h>

namespace gesturegen {

class BatchShards {
 public:
  virtual ~BatchShards() = default;
  // Σ over every rank, in place. A collective: every rank calls it the same number of times in
  // the same order (data_parallel.h implements it).
  virtual void sum_in_place(torch::Tensor& tensor) = 0;
  virtual int ranks() const = 0;  // W
  virtual int rank() const = 0;   // R, in [0, W)
};

// The run's BatchShards while a data-parallel training runs in this process; nullptr otherwise.
BatchShards* batch_shards();
// Sets it for the lifetime of the guard.
class BatchShardsScope {
 public:
  explicit BatchShardsScope(BatchShards* shards);
  ~BatchShardsScope();
  BatchShardsScope(const BatchShardsScope&) = delete;
  BatchShardsScope& operator=(const BatchShardsScope&) = delete;

 private:
  BatchShards* previous_;
};

// Σ over ranks of `local`; its gradient is Σ over ranks of the output's gradient.
torch::Tensor sum_over_ranks(const torch::Tensor& local, BatchShards& shards);

}  // namespace gesturegen
