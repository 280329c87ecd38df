// Fréchet distance (FGD's formula) against answers computed another way: closed forms for one
// dimension and for diagonal covariances, a pure shift, and for full covariances the trace of
// (Σ₁Σ₂)^{1/2} from the complex eigenvalues of the non-symmetric product.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Eigenvalues>

#include "core/common/input_error.h"
#include "core/metrics/frechet_distance.h"

using namespace gesturegen;

namespace {
Eigen::MatrixXd random_samples(int rows, int cols, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = normal(rng);
  return m;
}

double sample_mean(const Eigen::VectorXd& v) { return v.sum() / double(v.size()); }
double sample_sd(const Eigen::VectorXd& v) {
  const double m = sample_mean(v);
  return std::sqrt((v.array() - m).square().sum() / double(v.size() - 1));
}
}  // namespace

TEST(FrechetDistance, OneDimensionIsMeanGapSquaredPlusSdGapSquared) {
  Eigen::MatrixXd a = random_samples(200, 1, 1, 2.0), b = random_samples(150, 1, 2, 0.5);
  b.array() += 3.0;
  const double expected = std::pow(sample_mean(a.col(0)) - sample_mean(b.col(0)), 2) +
                          std::pow(sample_sd(a.col(0)) - sample_sd(b.col(0)), 2);
  EXPECT_NEAR(frechet_distance(a, b), expected, 1e-9);
}

TEST(FrechetDistance, IndependentDimensionsAddUp) {
  // Uncorrelated columns (checked below) have diagonal covariances, where the distance is the
  // sum of the per-column 1-D distances.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 2), b = Eigen::MatrixXd::Zero(4, 2);
  a << 1, 0, -1, 0, 0, 2, 0, -2;   // Σ = diag(2/3, 8/3), μ = 0
  b << 3, 1, 1, 1, 2, 4, 2, 0;     // column 0: {3,1,2,2}, column 1: {1,1,4,0}
  const Eigen::MatrixXd centred = b.rowwise() - b.colwise().mean();
  ASSERT_NEAR(centred.col(0).dot(centred.col(1)), 0.0, 1e-12) << "the test data must be uncorrelated";
  double expected = 0;
  for (int c = 0; c < 2; ++c)
    expected += std::pow(sample_mean(a.col(c)) - sample_mean(b.col(c)), 2) +
                std::pow(sample_sd(a.col(c)) - sample_sd(b.col(c)), 2);
  EXPECT_NEAR(frechet_distance(a, b), expected, 1e-9);
}

TEST(FrechetDistance, SameSetIsZeroAndAShiftCostsItsSquaredLength) {
  const Eigen::MatrixXd a = random_samples(100, 5, 3);
  EXPECT_NEAR(frechet_distance(a, a), 0.0, 1e-9);
  Eigen::VectorXd shift(5);
  shift << 1, -2, 0.5, 0, 3;
  const Eigen::MatrixXd b = a.rowwise() + shift.transpose();
  EXPECT_NEAR(frechet_distance(a, b), shift.squaredNorm(), 1e-8);
}

TEST(FrechetDistance, FullCovariancesMatchTheComplexEigenvalueForm) {
  const Eigen::MatrixXd mix = random_samples(4, 4, 9);
  const Eigen::MatrixXd a = random_samples(300, 4, 4), b = random_samples(250, 4, 5) * mix;
  auto covariance = [](const Eigen::MatrixXd& s) {
    const Eigen::MatrixXd c = s.rowwise() - s.colwise().mean();
    return Eigen::MatrixXd(c.transpose() * c / double(s.rows() - 1));
  };
  const Eigen::MatrixXd sa = covariance(a), sb = covariance(b);
  Eigen::EigenSolver<Eigen::MatrixXd> product(sa * sb);
  const double trace_root = product.eigenvalues().cwiseSqrt().real().sum();
  const double expected = (a.colwise().mean() - b.colwise().mean()).squaredNorm() + sa.trace() + sb.trace() - 2 * trace_root;
  EXPECT_NEAR(frechet_distance(a, b), expected, 1e-7 * expected);
}

TEST(FrechetDistance, RefusesTooFewSamplesAndWidthMismatch) {
  EXPECT_THROW(frechet_distance(random_samples(1, 3, 1), random_samples(5, 3, 2)), InputError);
  EXPECT_THROW(frechet_distance(random_samples(5, 3, 1), random_samples(5, 4, 2)), InputError);
}
