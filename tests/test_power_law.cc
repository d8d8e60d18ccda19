// Mirror test of src/power_law: exact power laws, an independent least-squares solve, and the
// interval's coverage on noisy data.
#include <Eigen/Dense>
#include <boost/random/normal_distribution.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "src/errors.h"
#include "src/power_law.h"
#include "src/rng.h"

using namespace granforce;

TEST_CASE("an exact power law is recovered exactly", "[unit]") {
  std::vector<double> x, y;
  for (int i = 1; i <= 10; ++i) {
    x.push_back(i);
    y.push_back(3.0 * std::pow(i, -1.5));
  }
  const PowerLawFit f = fit_power_law(x, y);
  CHECK(f.exponent == Approx(-1.5).epsilon(1e-10));
  CHECK(f.prefactor == Approx(3.0).epsilon(1e-10));
  CHECK(f.exponent_stderr < 1e-8);
  CHECK(f.dof == 8);
}

// The normal equations against Eigen's Householder QR of the weighted design matrix [√w, √w ln x]
// on one noisy data set (seed 5): the same minimum and the same covariance to 1e-10.
TEST_CASE("the closed form agrees with a QR least-squares solve", "[unit]") {
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  Rng rng = make_stream(5, 0);
  std::vector<double> x, y, e;
  for (int i = 0; i < 15; ++i) {
    x.push_back(std::exp(0.3 * i) * 40.0);  // ln x far from 0: tests the centring
    const double yi = 0.7 * std::pow(x.back(), -1.3) * std::exp(0.1 * normal(rng));
    y.push_back(yi);
    e.push_back((0.05 + 0.01 * i) * yi);
  }
  const PowerLawFit f = fit_power_law(x, y, e);
  Eigen::MatrixXd X(15, 2);
  Eigen::VectorXd b(15);
  for (int i = 0; i < 15; ++i) {
    const double sw = y[i] / e[i];
    X(i, 0) = sw;
    X(i, 1) = sw * std::log(x[i]);
    b[i] = sw * std::log(y[i]);
  }
  const Eigen::Vector2d p = X.householderQr().solve(b);
  const Eigen::Matrix2d cov = (X.transpose() * X).inverse();
  const double chi2 = (X * p - b).squaredNorm() / 13.0;
  const double scale = std::max(1.0, chi2);
  CHECK(f.exponent == Approx(p[1]).epsilon(1e-10));
  CHECK(f.prefactor == Approx(std::exp(p[0])).epsilon(1e-10));
  CHECK(f.chi2_per_dof == Approx(chi2).epsilon(1e-10));
  CHECK(f.exponent_stderr == Approx(std::sqrt(cov(1, 1) * scale)).epsilon(1e-10));
  CHECK(f.correlation == Approx(cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1))).epsilon(1e-10));
}

TEST_CASE("power-law fit rejects bad input", "[unit]") {
  CHECK_THROWS_AS(fit_power_law({1, 2}, {1, 2}), InputError);
  CHECK_THROWS_AS(fit_power_law({1, 2, 3}, {1, -2, 3}), InputError);
  CHECK_THROWS_AS(fit_power_law({1, 2, 3}, {1, 2}), InputError);
  CHECK_THROWS_AS(fit_power_law({1, 2, 3}, {1, 2, 3}, {0.1, 0.0, 0.1}), InputError);
  CHECK_THROWS_AS(fit_power_law({2, 2, 2}, {1, 2, 3}), NumericalError);
}

// 1000 data sets of 12 points, log-normal noise of 5 % (seed 11). The 68.27 % (t, unweighted) and
// the weighted normal intervals must contain k = -2 in 68.27 % ± 5 % of the sets: the binomial
// spread is 1.47 %, so ±5 % is 3.4σ, false-failure rate about 0.07 % per check.
TEST_CASE("power-law intervals cover the true exponent", "[stat]") {
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  Rng rng = make_stream(11, 0);
  int hit_t = 0, hit_w = 0;
  const int sets = 1000;
  for (int s = 0; s < sets; ++s) {
    std::vector<double> x, y, e;
    for (int i = 0; i < 12; ++i) {
      const double xi = 1.0 + i;
      const double yi = 2.0 * std::pow(xi, -2.0) * std::exp(0.05 * normal(rng));
      x.push_back(xi);
      y.push_back(yi);
      e.push_back(0.05 * yi);
    }
    const PowerLawFit t = fit_power_law(x, y, {}, 0.6827);
    const PowerLawFit w = fit_power_law(x, y, e, 0.6827);
    hit_t += t.ci_low <= -2.0 && -2.0 <= t.ci_high;
    hit_w += w.ci_low <= -2.0 && -2.0 <= w.ci_high;
  }
  CHECK(std::abs(hit_t / double(sets) - 0.6827) < 0.05);
  CHECK(std::abs(hit_w / double(sets) - 0.6827) < 0.05);
}

#ifdef CHECK_EQ
#error "glog's CHECK macros are visible in a test"
#endif
