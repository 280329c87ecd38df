#include "core/metrics/diversity_metrics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/input_error.h"
#include "core/metrics/vector_angle.h"

namespace gesturegen {

namespace {

// Velocities are computed in double so that a still joint (identical frames) gives exactly
// zero and no rounding noise is mistaken for a direction.
Eigen::Vector3d velocity(const PoseSequence& y, Eigen::Index p, int bone) {
  return (bone_vector(y, p, bone) - bone_vector(y, p - 1, bone)).cast<double>();
}

}  // namespace

double absolute_diversity(const PoseSequence& y, double threshold_deg) {
  const Eigen::Index l = y.rows();
  if (l < 3)
    throw InputError("sequence", "frames",
                     "has " + std::to_string(l) + " frames; e_absdiv needs at least 3");
  double sum_over_bones = 0;
  for (int j = 0; j < ted10::kBoneCount; ++j) {
    int changes = 0;
    for (Eigen::Index t = 2; t < l; ++t)
      if (angle_between_deg(velocity(y, t, j), velocity(y, t - 1, j), 0.0) > threshold_deg) ++changes;
    sum_over_bones += static_cast<double>(changes) / static_cast<double>(l - 2);
  }
  return sum_over_bones / ted10::kBoneCount;
}

double synchronisation_error(const PoseSequence& generated, const PoseSequence& reference) {
  if (generated.rows() != reference.rows())
    throw InputError("generated", "frames",
                     std::to_string(generated.rows()) + " frames against " +
                         std::to_string(reference.rows()) + " in the reference; lengths must be equal");
  const Eigen::Index l = generated.rows();
  if (l < 2) throw InputError("sequence", "frames", "e_syn needs at least 2 frames");
  double sum = 0;
  for (int j = 0; j < ted10::kBoneCount; ++j)
    for (Eigen::Index p = 1; p < l; ++p)
      sum += std::abs(velocity(generated, p, j).norm() - velocity(reference, p, j).norm());
  return sum / (static_cast<double>(ted10::kBoneCount) * static_cast<double>(l - 1));
}

DiversityAccumulator::DiversityAccumulator(std::vector<double> thresholds_deg)
    : thresholds_(std::move(thresholds_deg)), absdiv_sum_(thresholds_.size(), 0.0) {
  for (double t : thresholds_)
    if (!(t >= 0.0 && t <= 180.0))
      throw InputError("threshold", std::to_string(t), "must be an angle between 0 and 180 degrees");
}

void DiversityAccumulator::add(const PoseSequence& generated, const PoseSequence& reference) {
  const double e_syn = synchronisation_error(generated, reference);
  for (size_t i = 0; i < thresholds_.size(); ++i)
    absdiv_sum_[i] += absolute_diversity(generated, thresholds_[i]);
  e_syn_sum_ += e_syn;
  ++segments_;
}

DiversityReport DiversityAccumulator::report() const {
  DiversityReport report;
  report.segments = segments_;
  if (segments_ == 0) throw InputError("metrics", "segments", "no segments were given");
  report.e_syn = e_syn_sum_ / segments_;
  for (size_t i = 0; i < thresholds_.size(); ++i) {
    const double absdiv = absdiv_sum_[i] / segments_;
    report.e_absdiv[thresholds_[i]] = absdiv;
    report.e_div[thresholds_[i]] =
        report.e_syn > 0 ? std::optional<double>(absdiv / report.e_syn) : std::nullopt;
  }
  return report;
}

DiversityReport diversity_metrics(const PoseSequence& generated, const PoseSequence& reference,
                                  const std::vector<double>& thresholds_deg) {
  DiversityAccumulator accumulator(thresholds_deg);
  accumulator.add(generated, reference);
  return accumulator.report();
}

}  // namespace gesturegen

namespace gesturegen {

std::string threshold_key(double threshold_deg) {
  if (threshold_deg == std::floor(threshold_deg)) return std::to_string(static_cast<long>(threshold_deg));
  std::string text = std::to_string(threshold_deg);
  text.erase(text.find_last_not_of('0') + 1);
  return text;
}

nlohmann::json to_json(const DiversityReport& report) {
  nlohmann::json absdiv = nlohmann::json::object(), div = nlohmann::json::object();
  for (const auto& [threshold, value] : report.e_absdiv) absdiv[threshold_key(threshold)] = value;
  for (const auto& [threshold, value] : report.e_div)
    div[threshold_key(threshold)] = value ? nlohmann::json(*value) : nlohmann::json(nullptr);
  return {{"e_syn", report.e_syn}, {"e_absdiv", absdiv}, {"e_div", div}, {"segments", report.segments}};
}

}  // namespace gesturegen
