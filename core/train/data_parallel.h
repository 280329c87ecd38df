#pragma once
// Data-parallel training over processes and machines (docs/training.md) on PyTorch's own
// distributed layer, c10d: rank 0 serves a TCPStore at MASTER_ADDR:MASTER_PORT for the
// rendezvous, and the ranks talk through a Gloo process group over TCP (the backend torchrun and
// DDP use on CPUs). The trainer asks for a handful of collectives, each named after what it
// does for training; all of them must be called by every rank in the same order.
//
// A rank that dies closes its sockets, and every other rank's next collective fails at once; a
// rank that hangs makes the others fail after `timeout`. Either way the survivors throw
// RankLost, whose message says which rank noticed what, instead of waiting forever.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "core/common/rank_layout.h"
#include "core/model/batch_shards.h"

namespace gesturegen {

class RankLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DataParallelGroup : public BatchShards {
 public:
  // Joins the run; rank 0 waits up to `timeout` for every other rank to arrive, the others
  // as long for rank 0's store. Throws RankLost when the rendezvous fails.
  DataParallelGroup(const RankLayout& layout, std::chrono::seconds timeout);
  ~DataParallelGroup() override;
  DataParallelGroup(const DataParallelGroup&) = delete;
  DataParallelGroup& operator=(const DataParallelGroup&) = delete;

  int rank() const override { return layout_.rank; }
  int world() const { return layout_.world; }
  const RankLayout& layout() const { return layout_; }

  // Σ over ranks, in place (SyncedBatchNorm1d's statistics).
  void sum_in_place(torch::Tensor& tensor) override;
  int ranks() const override { return layout_.world; }
  // Each value's mean over the ranks (the losses a batch line logs, all ranks alike).
  std::vector<double> mean_over_ranks(const std::vector<double>& values);
  // Replaces each parameter's gradient by its mean over the ranks, in one all-reduce. A
  // parameter no rank gave a gradient keeps none (as in one process, Adam then skips it).
  void average_gradients(const std::vector<torch::Tensor>& parameters);
  // The ranks' equally shaped tensors concatenated along dim 0 in rank order: with contiguous
  // shards, the global batch's rows in the global order.
  torch::Tensor gather_rows(const torch::Tensor& local);
  // Every rank's value, in rank order.
  std::vector<int64_t> gather_values(int64_t value);
  // Returns when every rank has called it; waits up to `timeout` (rank 0's validation).
  void wait_for_every_rank(const char* what, std::chrono::seconds timeout);

  // Wall time spent in this group's collectives since the last call, by kind: batch_norm,
  // gradients, losses (all-reduces), gathers (all-gathers), waiting (barriers). It includes
  // the time a rank waits for slower ones.
  std::map<std::string, double> take_collective_seconds();

 private:
  struct Backend;
  RankLayout layout_;
  std::unique_ptr<Backend> backend_;
  std::map<std::string, double> collective_seconds_;
};

// The 64-bit FNV-1a hash (fnv1a_hash.h) of the tensors' bytes: equal on two ranks exactly when their bytes are
// (up to a hash collision), for checking that every rank holds the same weights and memory.
uint64_t bytes_fingerprint(const std::vector<torch::Tensor>& tensors);

}  // namespace gesturegen
