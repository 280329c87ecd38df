#include "core/runtime/retrieved_motion.h"

namespace gesturegen::runtime {

Sequences aligned_retrieved_motion(const Sequences& motion, const std::vector<int64_t>& words,
                                   const std::vector<int64_t>& retrieved_words) {
  const int64_t frames = motion.frames, dims = motion.channels();
  Sequences out{Matrix::Zero(dims + 1, motion.values.cols()), motion.batch, frames};
  // Candidate shifts in tie-break order: 0, +1, −1, +2, −2, …
  std::vector<int64_t> shifts = {0};
  for (int64_t d = 1; d < frames; ++d) shifts.push_back(d), shifts.push_back(-d);
  for (int64_t b = 0; b < motion.batch; ++b) {
    const int64_t* own = words.data() + b * frames;
    const int64_t* theirs = retrieved_words.data() + b * frames;
    auto agreements = [&](int64_t shift) {
      int64_t count = 0;
      for (int64_t t = 0; t < frames; ++t) {
        const int64_t source = t - shift;
        count += own[t] != 0 && source >= 0 && source < frames && own[t] == theirs[source];
      }
      return count;
    };
    int64_t best = 0, best_count = agreements(0);
    for (size_t i = 1; i < shifts.size(); ++i)
      if (const int64_t c = agreements(shifts[i]); c > best_count) best = shifts[i], best_count = c;
    for (int64_t t = 0; t < frames; ++t) {
      const int64_t source = t - best;
      const int64_t held = std::clamp<int64_t>(source, 0, frames - 1);
      out.values.col(b * frames + t).head(dims) = motion.values.col(b * frames + held);
      out.values(dims, b * frames + t) =
          float(own[t] != 0 && source >= 0 && source < frames && own[t] == theirs[source]);
    }
  }
  return out;
}

}  // namespace gesturegen::runtime
