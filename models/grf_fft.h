// Fast Gaussian random field by circulant embedding (Dietrich & Newsam, SIAM J. Sci. Comput. 18,
// 1088 (1997); Wood & Chan, J. Comput. Graph. Stat. 3, 409 (1994)), then bilinear interpolation
// to the contact points.
//
// Grid: nodes g = (i h, j h) covering the wall, nx × ny; embedded in a periodic mx × my torus,
// padded against wrap-around by the covariance's range ρ (|C(r)| < 1e-3 C(0) beyond ρ):
//   mx >= nx - 1 + ρ/h (default): a lag d of the wall has torus distance min(d, mx - d), and
//      mx - d >= ρ, so a wrapped lag pairs C(d) with C(mx - d), both below 1e-3 C(0): the
//      covariance error is at most 1e-3 C(0) (added to the stated error when any lag wraps);
//   mx >= max(2(nx-1), nx - 1 + ρ/h) with exact_embedding: every lag is a true lag (classic
//      minimal circulant embedding), twice the size when the wall is larger than ρ.
// The torus covariance c(d) = C(h |min-image(d)|) is diagonalised by the FFT, λ = FFT(c); with ε
// complex iid N(0, 1), Z = FFT(√(λ/M) ε) has Re Z and Im Z independent with covariance c on the
// grid (M = mx·my). Negative λ mean the embedding is not positive definite: they are clipped if
// their mass Σ|λ₋| / Σλ₊ is at most max_negative_fraction (clipping changes every covariance by at
// most Σ|λ₋|/M, added to the stated error); else the torus is doubled (up to max_doublings times)
// and if that does not help a NumericalError names the covariance.
//
// Periodic wall (WallGeometry::periodic): the torus is the wall's own period, mx = lx / hx and
// my = ly / hy nodes (hx, hy <= h, FFT-friendly counts), with no padding and no wrapped-lag error:
// the torus covariance c(d) = C(|min-image lag|) is the one the analyser's minimum-image distances
// assume. It has no larger torus to double into, so negative eigenvalue mass beyond the clipping
// limit is a NumericalError.
//
// Interpolation: Y(p) = Σ_a w_a(p) Z(g_a) over the 4 nodes of p's cell, plus an independent
// N(0, C(0) - Var_interp(p)) term, so every point has the exact variance C(0) (the marginal
// transform needs N(0, 1) marginals). A covariance's nugget stays off the grid (the grid carries
// C(0+)) and enters through that per-point term. Off the diagonal the interpolated covariance is
// Σ_ab w_a(p) w_b(q) C(|g_a - g_b|); stated_error() is its largest deviation from C(|p - q|) over
// probe pairs at lags 0.25h … 3ℓ, plus the clipping bound. Refuses (InputError) a spacing coarser
// than half the covariance's resolution length, which could not represent the correlation.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "models/grf_covariance.h"
#include "src/rng.h"
#include "src/wall_force_field.h"

namespace granforce {

struct Stencil;  // a point's grid cell and bilinear weights (grf_fft.cc)

struct FftGrfOptions {
  double spacing = 0;                   // grid spacing h; 0: resolution_length / 8
  double max_negative_fraction = 1e-3;  // clipped eigenvalue mass allowed, Σ|λ₋| / Σλ₊
  int max_doublings = 3;                // torus doublings tried before clipping
  long max_grid_nodes = 1L << 25;       // padded torus size limit (16 bytes per node, twice)
  bool exact_embedding = false;         // torus >= 2(n-1): no wrapped lags (see above)
};

class FftGrf {
 public:
  FftGrf(const WallGeometry& wall, const Eigen::Matrix2Xd& points, const IsotropicCovariance& cov,
         const FftGrfOptions& options = {});
  // One field at the points, from a half-spectrum (complex-to-real) transform: half the normals
  // and half the transform of a pair.
  Eigen::VectorXd sample(Rng& rng) const;
  // Two independent fields from one complex FFT (real and imaginary part).
  std::pair<Eigen::VectorXd, Eigen::VectorXd> sample_pair(Rng& rng) const;

  double spacing() const { return h_; }  // hx (= hy off a periodic wall)
  double spacing_y() const { return hy_; }
  int grid_x() const { return nx_; }
  int grid_y() const { return ny_; }
  int torus_x() const { return mx_; }
  int torus_y() const { return my_; }
  double negative_fraction() const { return negative_fraction_; }  // clipped Σ|λ₋| / Σλ₊
  double stated_error() const { return stated_error_; }            // bound on |Cov - C|, see above
  // Exact covariance of the interpolated field between points p and q (the test oracle).
  double interpolated_covariance(const Eigen::Vector2d& p, const Eigen::Vector2d& q) const;

 private:
  Stencil cell(double x, double y) const;      // the stencil of point (x, y), wrapped on a periodic torus
  size_t node(const Stencil& s, int a) const;  // grid index of the stencil's node a
  void interpolate(const std::vector<double>& grid, const Eigen::VectorXd& nugget, Eigen::VectorXd& out) const;
  void synthesize(Rng& rng, std::vector<double>& re, std::vector<double>& im) const;
  void synthesize_real(Rng& rng, std::vector<double>& grid) const;
  double probe_error() const;

  const IsotropicCovariance* cov_;
  Eigen::Matrix2Xd points_;
  double h_, hy_;  // grid spacings along x (h_) and y
  bool periodic_ = false;
  WallGeometry wall_;
  int nx_, ny_, mx_, my_;
  std::vector<double> sqrt_lambda_;  // √(λ/M), mx·my, row-major (x slow, y fast)
  Eigen::VectorXd nugget_sd_;        // √(C(0) - Var_interp(p)) per point
  double negative_fraction_ = 0;
  double clip_bound_ = 0;
  double wrap_bound_ = 0;
  double stated_error_ = 0;
};

}  // namespace granforce
