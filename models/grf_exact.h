// Exact Gaussian random field at given points: Z = L ξ with L Lᵀ = K, K_ij = C(|p_i - p_j|), ξ iid
// N(0, 1) (Cholesky factor by Eigen's blocked LLT). Cost O(n³/3) once, O(n²) per realisation; the
// reference method that the fast one is checked against. On a periodic wall (WallGeometry::periodic)
// the distances are minimum-image, as the analyser measures them there: a contact near one edge is
// correlated with its neighbours across the seam.
//
// Positive definiteness: if the plain factorisation fails, a jitter ε·C(0) is added to the diagonal,
// ε = 1e-12, 1e-10, 1e-8, 1e-6 (a floating-point rescue for nearly singular smooth kernels, reported
// in jitter()); if that fails too, the covariance is not positive definite at these points and a
// NumericalError names it. The jitter is the method's whole covariance error (only the diagonal).
#pragma once

#include <Eigen/Core>
#include <Eigen/Cholesky>

#include "models/grf_covariance.h"
#include "src/rng.h"
#include "src/wall_force_field.h"

namespace granforce {

class ExactGrf {
 public:
  ExactGrf(const Eigen::Matrix2Xd& points, const IsotropicCovariance& cov, const WallGeometry& wall = {});
  Eigen::VectorXd sample(Rng& rng) const;
  double jitter() const { return jitter_; }  // absolute value added to the diagonal (0 if none)
  // max_ij |(L Lᵀ)_ij - C(r_ij)| over `pairs` pairs drawn with a fixed internal seed (O(pairs·n)).
  double reconstruction_error(int pairs = 2000) const;
  Eigen::Index size() const { return points_.cols(); }

 private:
  Eigen::Matrix2Xd points_;
  WallGeometry wall_;
  const IsotropicCovariance* cov_;
  Eigen::MatrixXd chol_;  // lower triangle L
  double jitter_ = 0;
};

}  // namespace granforce
