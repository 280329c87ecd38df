#include "core/metrics/vector_angle.h"

#include <cmath>

#include <Eigen/Geometry>

namespace gesturegen {

double angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double without_direction) {
  if (a.squaredNorm() == 0.0 || b.squaredNorm() == 0.0) return without_direction;
  // atan2 of |a × b| and a·b rather than arccos of the normalised dot product: arccos is
  // ill-conditioned near 0°, where a rounding error of 1e-16 in the cosine becomes 1e-6° (a still
  // bone would seem to move), while the cross product of equal vectors is exactly zero.
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

}  // namespace gesturegen
