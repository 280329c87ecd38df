#include "core/metrics/motion_comparison.h"

#include "core/metrics/frechet_distance.h"

namespace gesturegen {

MotionComparison compare_motion(const MotionSamples& generated, const MotionSamples& reference) {
  MotionComparison comparison;
  comparison.generated = motion_statistics(generated);
  comparison.reference = motion_statistics(reference);
  comparison.pose_frechet_distance = frechet_distance(generated.pose_features(), reference.pose_features());
  return comparison;
}

nlohmann::json to_json(const MotionComparison& comparison) {
  const nlohmann::json generated = to_json(comparison.generated), reference = to_json(comparison.reference);
  // Ratios are taken from the two JSON objects so that a figure added to MotionStatistics gets
  // its ratio without a second list to keep in step.
  nlohmann::json ratios = nlohmann::json::object();
  for (const auto& [key, value] : generated.items()) {
    if (key == "clips" || key == "frames") continue;
    const nlohmann::json& base = reference.at(key);
    const bool defined = value.is_number() && base.is_number() && base.get<double>() != 0.0;
    ratios[key] = defined ? nlohmann::json(value.get<double>() / base.get<double>()) : nlohmann::json(nullptr);
  }
  return {{"generated", generated},
          {"reference", reference},
          {"pose_frechet_distance", comparison.pose_frechet_distance},
          {"ratios", ratios}};
}

}  // namespace gesturegen
