#include "core/train/training_progress.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace gesturegen {

namespace {
std::string format_duration(double seconds) {
  const int64_t s = int64_t(std::max(0.0, seconds));
  char text[32];
  std::snprintf(text, sizeof text, "%02lld:%02lld:%02lld", (long long)(s / 3600), (long long)(s / 60 % 60), (long long)(s % 60));
  return text;
}
}  // namespace

TrainingProgress::TrainingProgress(std::ostream* out) : out_(out), start_(std::chrono::steady_clock::now()) {}

double TrainingProgress::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void TrainingProgress::batch_done(const char* stage, int64_t epoch, int64_t epochs, int64_t batch,
                                  int64_t batches_per_epoch, int64_t batch_size, const nlohmann::json& loss) {
  ++batches_done_;
  if (!out_ || (batch % 10 != 0 && batch + 1 != batches_per_epoch)) return;
  const double elapsed = seconds();
  const int64_t total = epochs * batches_per_epoch;
  const int64_t done = epoch * batches_per_epoch + batch + 1;
  const double rate = elapsed > 0 ? batches_done_ / elapsed : 0;
  *out_ << stage << " epoch " << epoch + 1 << "/" << epochs << " batch " << batch + 1 << "/" << batches_per_epoch
        << "  loss " << loss << "  " << int(rate * batch_size) << " seg/s  ETA "
        << format_duration(rate > 0 ? (total - done) / rate : 0) << "\n" << std::flush;
}

void TrainingProgress::validation(const char* stage, int64_t epoch, double l1, double mean_pose_l1) {
  if (!out_) return;
  *out_ << stage << " epoch " << epoch + 1 << " validation L1 " << l1 << " (mean pose " << mean_pose_l1 << ")\n"
        << std::flush;
}

}  // namespace gesturegen
