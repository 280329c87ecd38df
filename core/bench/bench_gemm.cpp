// bench gemm: a square float GEMM's GFLOP/s, what this machine's BLAS can do.
#include <torch/torch.h>

#include "core/bench/bench_harness.h"
#include "core/bench/benchmark_list.h"

namespace gesturegen {

nlohmann::json bench_gemm(const BenchOptions& options) {
  const int64_t n = options.quick ? 512 : 1024;
  const auto a = torch::randn({n, n}), b = torch::randn({n, n});
  const double s = seconds_per_call([&] { (void)torch::mm(a, b); }, options.min_seconds);
  const double gflops = 2.0 * double(n) * double(n) * double(n) / s / 1e9;
  say(options, "GEMM " + std::to_string(n) + "² : " + std::to_string(gflops) + " GFLOP/s");
  return {{"gemm", {{"n", n}, {"gflop_per_s", gflops}}}};
}

}  // namespace gesturegen
