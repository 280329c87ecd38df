#include "core/metrics/frechet_distance.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "core/common/input_error.h"

namespace gesturegen {

namespace {

struct Gaussian {
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
};

Gaussian fit(const Eigen::MatrixXd& samples) {
  Gaussian g;
  g.mean = samples.colwise().mean().transpose();
  const Eigen::MatrixXd centred = samples.rowwise() - g.mean.transpose();
  g.covariance = centred.transpose() * centred / double(samples.rows() - 1);
  return g;
}

Eigen::MatrixXd symmetric_sqrt(const Eigen::MatrixXd& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(m);
  const Eigen::VectorXd roots = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return solver.eigenvectors() * roots.asDiagonal() * solver.eigenvectors().transpose();
}

}  // namespace

double frechet_distance(const Eigen::MatrixXd& features_a, const Eigen::MatrixXd& features_b) {
  if (features_a.rows() < 2 || features_b.rows() < 2)
    throw InputError("features", "samples", "a Fréchet distance needs at least 2 samples on each side (got " +
                                                std::to_string(features_a.rows()) + " and " +
                                                std::to_string(features_b.rows()) + ")");
  if (features_a.cols() != features_b.cols())
    throw InputError("features", "dimensions", "the two sets differ in width (" + std::to_string(features_a.cols()) +
                                                   " and " + std::to_string(features_b.cols()) + ")");
  const Gaussian a = fit(features_a), b = fit(features_b);
  const Eigen::MatrixXd root_a = symmetric_sqrt(a.covariance);
  const Eigen::MatrixXd middle = root_a * b.covariance * root_a;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver((middle + middle.transpose()) / 2.0, Eigen::EigenvaluesOnly);
  const double trace_root = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
  const double distance = (a.mean - b.mean).squaredNorm() + a.covariance.trace() + b.covariance.trace() - 2.0 * trace_root;
  return std::max(0.0, distance);
}

}  // namespace gesturegen
