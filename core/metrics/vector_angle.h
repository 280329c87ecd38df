#pragma once
// The angle between two 3-vectors, in degrees — the one formula the velocity metrics
// (diversity_metrics.h) and the motion statistics (motion_samples.h) share.
#include <Eigen/Core>

namespace gesturegen {

// The angle in [0, 180], computed as degrees(atan2(|a × b|, a·b)): the same angle as
// arccos(a·b / |a||b|), but exact for equal vectors and accurate for small angles, and no length
// is assumed to be 1. A zero vector has no direction: the angle is then `without_direction`, which each metric chooses
// (0° for the velocity metrics: no change; 90° for the semantic error: as far as orthogonal).
double angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double without_direction);

}  // namespace gesturegen
