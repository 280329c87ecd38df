#pragma once
// The human-readable lines a training run prints as it goes (TrainOptions::progress): a batch
// line every tenth batch and at each epoch's end, with the speed so far and the time left in the
// stage, and each epoch's validation L1. Torch-free.
#include <chrono>
#include <cstdint>
#include <ostream>

#include <nlohmann/json.hpp>

namespace gesturegen {

class TrainingProgress {
 public:
  // Quiet when `out` is nullptr. The clock starts now: the speed counts this call's batches only.
  explicit TrainingProgress(std::ostream* out);

  // One batch trained (batch of batches_per_epoch in epoch of epochs, all 0-based); prints when due.
  void batch_done(const char* stage, int64_t epoch, int64_t epochs, int64_t batch, int64_t batches_per_epoch,
                  int64_t batch_size, const nlohmann::json& loss);
  void validation(const char* stage, int64_t epoch, double l1, double mean_pose_l1);

  double seconds() const;  // since construction

 private:
  std::ostream* out_;
  std::chrono::steady_clock::time_point start_;
  int64_t batches_done_ = 0;
};

}  // namespace gesturegen
