#include "models/grf_exact.h"

#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <sstream>

#include "src/errors.h"

namespace granforce {

ExactGrf::ExactGrf(const Eigen::Matrix2Xd& points, const IsotropicCovariance& cov, const WallGeometry& wall)
    : points_(points), wall_(wall), cov_(&cov) {
  const Eigen::Index n = points.cols();
  if (n == 0) throw InputError("GRF: no points");
  const double c0 = cov(0.0);
  if (!(c0 > 0) || !std::isfinite(c0))
    throw NumericalError("covariance " + cov.name() + " has no positive variance C(0)");
  // Factorised in place (the lower triangle only is filled and read); rebuilt for each jitter.
  chol_.resize(n, n);
  for (double eps : {0.0, 1e-12, 1e-10, 1e-8, 1e-6}) {
#pragma omp parallel for schedule(dynamic, 16)
    for (Eigen::Index j = 0; j < n; ++j) {
      chol_(j, j) = c0 * (1.0 + eps);
      for (Eigen::Index i = j + 1; i < n; ++i) chol_(i, j) = cov(wall_.separation(points.col(j), points.col(i)).norm());
    }
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(chol_);
    if (llt.info() == Eigen::Success && chol_.diagonal().allFinite()) {
      chol_.triangularView<Eigen::StrictlyUpper>().setZero();
      jitter_ = eps * c0;
      return;
    }
  }
  std::ostringstream s;
  s << "covariance " << cov.name() << " is not positive definite at these " << n
    << " points (Cholesky failed even with jitter 1e-6·C(0) on the diagonal)";
  throw NumericalError(s.str());
}

Eigen::VectorXd ExactGrf::sample(Rng& rng) const {
  const Eigen::Index n = chol_.rows();
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd xi(n);
  for (Eigen::Index i = 0; i < n; ++i) xi[i] = normal(rng);
  return chol_.triangularView<Eigen::Lower>() * xi;
}

double ExactGrf::reconstruction_error(int pairs) const {
  Rng rng = make_stream(0x5eed, 1);
  const Eigen::Index n = chol_.rows();
  boost::random::uniform_int_distribution<Eigen::Index> pick(0, n - 1);
  double worst = 0;
  for (int p = 0; p < pairs; ++p) {
    const Eigen::Index i = pick(rng), j = (p % 8 == 0) ? i : pick(rng);
    const Eigen::Index m = std::min(i, j) + 1;
    const double llt = chol_.row(i).head(m).dot(chol_.row(j).head(m));
    worst = std::max(worst, std::abs(llt - (*cov_)(wall_.separation(points_.col(j), points_.col(i)).norm())));
  }
  return worst;
}

}  // namespace granforce
