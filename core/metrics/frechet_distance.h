#pragma once
// Fréchet distance between Gaussian fits of two sets of feature vectors — FGD (Fréchet Gesture
// Distance, DESIGN §6) when the features are the pose autoencoder's 32-d latents of 34-frame
// segments:
//   FD = |μ₁ − μ₂|² + tr(Σ₁ + Σ₂ − 2 (Σ₁ Σ₂)^{1/2})
// Σ are the unbiased sample covariances (n − 1), as the FID/FGD reference code computes them.
// tr((Σ₁Σ₂)^{1/2}) is taken as Σ √λᵢ over the eigenvalues of the symmetric Σ₁^{1/2} Σ₂ Σ₁^{1/2}
// (the same eigenvalues as Σ₁Σ₂), which needs no complex arithmetic; eigenvalues a hair below
// zero from rounding count as zero.
#include <Eigen/Core>

namespace gesturegen {

// Rows are samples. Throws InputError when either set has fewer than 2 rows or the column
// counts differ.
double frechet_distance(const Eigen::MatrixXd& features_a, const Eigen::MatrixXd& features_b);

}  // namespace gesturegen
