#include "core/model/batch_draws.h"

#include <functional>
#include <vector>

#include "core/model/batch_shards.h"

namespace gesturegen {

namespace {

// `draw(sizes)` called for the global batch, this rank's rows kept, on `like`'s device and dtype.
torch::Tensor this_ranks_rows(const torch::Tensor& like, int64_t batch_dim,
                              const std::function<torch::Tensor(std::vector<int64_t>)>& draw) {
  std::vector<int64_t> sizes = like.sizes().vec();
  const BatchShards* shards = batch_shards();
  const int64_t rows = sizes.at(batch_dim);
  if (shards) sizes[batch_dim] = rows * shards->ranks();
  torch::Tensor drawn = draw(sizes);
  if (shards) drawn = drawn.narrow(batch_dim, rows * shards->rank(), rows);
  return drawn.to(like.device(), like.scalar_type());
}

}  // namespace

torch::Tensor batch_dropout(const torch::Tensor& x, double p, bool training, int64_t batch_dim) {
  if (!training || p == 0.0) return x;
  const torch::Tensor kept = this_ranks_rows(x, batch_dim, [&](std::vector<int64_t> sizes) {
    return torch::bernoulli(torch::full(sizes, 1.0 - p, torch::kFloat32));
  });
  return p >= 1.0 ? x * kept : x * kept / (1.0 - p);
}

torch::Tensor batch_randn_like(const torch::Tensor& like, int64_t batch_dim) {
  return this_ranks_rows(like, batch_dim, [](std::vector<int64_t> sizes) { return torch::randn(sizes, torch::kFloat32); });
}

}  // namespace gesturegen
