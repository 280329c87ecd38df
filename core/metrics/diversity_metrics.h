#pragma once
// The paper's velocity metrics (§4.1; DESIGN §6), on ted10 direction-vector sequences.
//
// For one sequence y of l frames and each of the 9 bone vectors j:
//   v_p = y_p − y_{p−1}                               p = 2..l      (l − 1 velocities)
//   a_t = degrees(arccos(v_t·v_{t−1} / |v_t||v_{t−1}|))  t = 3..l   (l − 2 angles)
//   e_absdiv = #(a_t > δ) / (l − 2), averaged over the 9 bones
//   e_syn    = mean over bones and p of | |v̂_p| − |v_p| |   (generated v̂ against reference v)
//   e_div    = e_absdiv / e_syn
// A velocity of zero length has no direction: an angle that involves one counts as no change
// (0°), and the denominator stays l − 2. Over a data split, e_syn and e_absdiv are means over
// segments and e_div is the ratio of those means (the paper's Table 2 reads that way).
#include <map>
#include <optional>
#include <vector>

#include "core/skeleton/pose_sequence.h"

namespace gesturegen {

// The jitter ratio (docs/results.md) is e_absdiv at this threshold of generated motion over
// the ground truth's: sharp reversals of bone velocity beyond what the data has are jitter.
constexpr double kJitterThresholdDeg = 90.0;

// Fraction of velocity-direction changes sharper than threshold_deg, averaged over bones.
// Needs at least 3 frames (throws InputError otherwise).
double absolute_diversity(const PoseSequence& dir_vecs, double threshold_deg);

// Mean absolute difference of velocity magnitudes. Needs equal lengths of at least 2 frames.
double synchronisation_error(const PoseSequence& generated, const PoseSequence& reference);

struct DiversityReport {
  double e_syn = 0;
  std::map<double, double> e_absdiv;             // threshold (degrees) → e_absdiv
  std::map<double, std::optional<double>> e_div;  // threshold → e_div; nullopt when e_syn = 0
  int segments = 0;
};

// Accumulates segments (or whole sequences) of a data split and reports the paper's numbers.
class DiversityAccumulator {
 public:
  explicit DiversityAccumulator(std::vector<double> thresholds_deg = {90.0, 120.0});

  // Adds one generated segment with its reference; throws InputError on unequal lengths.
  void add(const PoseSequence& generated, const PoseSequence& reference);

  DiversityReport report() const;

 private:
  std::vector<double> thresholds_;
  double e_syn_sum_ = 0;
  std::vector<double> absdiv_sum_;
  int segments_ = 0;
};

// One-shot form over whole sequences (what `gesturegen metrics` prints).
DiversityReport diversity_metrics(const PoseSequence& generated, const PoseSequence& reference,
                                  const std::vector<double>& thresholds_deg = {90.0, 120.0});

}  // namespace gesturegen

#include <string>

#include <nlohmann/json.hpp>

namespace gesturegen {

// "90" for 90.0, "112.5" for 112.5: the key a threshold has in JSON reports.
std::string threshold_key(double threshold_deg);

// {"e_syn": …, "e_absdiv": {"90": …, "120": …}, "e_div": {"90": … | null, …}, "segments": n}
nlohmann::json to_json(const DiversityReport& report);

}  // namespace gesturegen
