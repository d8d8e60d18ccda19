// Mirror tests of models/grf_covariance, grf_exact, grf_fft, marginal_transform, grf_generator.
//
// Statistical tests: the sample covariance of M realisations at a pair (i, j) with known zero mean,
// ĉ = Σ Z_i Z_j / M, has standard error √((C_ii C_jj + C_ij²)/M) (Isserlis). Each checked pair gets
// a 4σ band (two-sided false-failure rate 6.3e-5 per pair); with at most 12 pairs per test the
// whole-test false-failure rate is below 1e-3. Seeds are fixed, so a failure is reproducible.
#include <algorithm>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/special_functions/bessel.hpp>
#include <boost/random/normal_distribution.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "models/force_pdfs.h"
#include "models/grf_covariance.h"
#include "models/grf_exact.h"
#include "models/grf_fft.h"
#include "models/grf_generator.h"
#include "models/grf_match.h"
#include "models/marginal_transform.h"
#include "src/errors.h"
#include "src/field_csv.h"

using namespace granforce;

namespace {

WallForceField random_layout(int n, double l, std::uint64_t seed) {
  Rng rng = make_stream(seed, 0);
  WallForceField f;
  f.wall = {l, l, 1.0};
  f.positions.resize(2, n);
  f.forces.resize(n);
  f.radii.setConstant(n, 0.5);
  for (int i = 0; i < n; ++i) {
    f.positions(0, i) = l * uniform01(rng);
    f.positions(1, i) = l * uniform01(rng);
    f.forces[i] = -std::log(1.0 - uniform01(rng));  // exponential forces, mean 1
  }
  return f;
}

// The field the --match tests match: a Gaussian copula on 3000 random points over 100 x 100 with a
// q-model (C = 1.8) marginal, fast method at h = 0.25; `prewarp` as in GrfOptions.
WallForceField copula_field(const CovarianceSpec& spec, bool prewarp, std::uint64_t layout_seed, std::uint64_t seed) {
  GrfOptions o;
  o.method = "fast";
  o.fft.spacing = 0.25;
  o.prewarp = prewarp;
  o.marginal = std::make_shared<QModelPdf>(1.8);
  Rng rng = make_stream(seed, 0);
  return GrfGenerator(make_covariance(spec), o).sample(random_layout(3000, 100.0, layout_seed), rng);
}

// C(r) bins of the --match tests: width 0.5, up to 15.
CorrelationOptions match_bins() {
  CorrelationOptions c;
  c.corr_bin = 0.5;
  c.corr_max = 15;
  return c;
}

// Pairs (i, j) whose distance is closest to each lag (lag 0: the pair (0, 0)).
std::vector<std::pair<int, int>> pairs_at(const Eigen::Matrix2Xd& p, const std::vector<double>& lags) {
  std::vector<std::pair<int, int>> out;
  for (double lag : lags) {
    std::pair<int, int> best{0, 0};
    double err = lag;
    for (int i = 0; i < p.cols(); ++i)
      for (int j = i + 1; j < p.cols(); ++j) {
        const double e = std::abs((p.col(i) - p.col(j)).norm() - lag);
        if (e < err) err = e, best = {i, j};
      }
    out.push_back(best);
  }
  return out;
}

struct CovCheck {
  double estimate, target, stderr_;
};

template <class Draw>
std::vector<CovCheck> sample_covariances(const Eigen::Matrix2Xd& p, const IsotropicCovariance& cov,
                                         const std::vector<std::pair<int, int>>& pairs, int m, Draw&& draw) {
  std::vector<double> sums(pairs.size(), 0.0);
  for (int r = 0; r < m; ++r) {
    const Eigen::VectorXd z = draw();
    for (size_t k = 0; k < pairs.size(); ++k) sums[k] += z[pairs[k].first] * z[pairs[k].second];
  }
  std::vector<CovCheck> out;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double c = cov((p.col(pairs[k].first) - p.col(pairs[k].second)).norm());
    out.push_back({sums[k] / m, c, std::sqrt((cov(0) * cov(0) + c * c) / m)});
  }
  return out;
}

}  // namespace

TEST_CASE("covariance families: closed forms and limits", "[unit][grf]") {
  CovarianceSpec s;
  s.length = 2.0;
  s.family = "matern";
  s.nu = 0.5;
  const auto matern = make_covariance(s);
  s.family = "exponential";
  const auto expo = make_covariance(s);
  for (double r : {0.0, 0.3, 1.0, 2.0, 5.0, 9.0})
    CHECK((*matern)(r) == Approx((*expo)(r)).epsilon(1e-10).margin(1e-14));
  // hyperuniform α = 2: (1 - x) e^{-x}, x = r²/2ℓ²; the 1F1 branch (α slightly off 2) is continuous.
  s.family = "hyperuniform";
  s.alpha = 2.0;
  const auto hu2 = make_covariance(s);
  s.alpha = 2.0 + 1e-7;
  const auto hu2b = make_covariance(s);
  for (double r : {0.0, 0.5, 1.5, 3.0, 6.0}) {
    const double x = r * r / 8.0;
    CHECK((*hu2)(r) == Approx((1 - x) * std::exp(-x)).margin(1e-14));
    CHECK((*hu2b)(r) == Approx((*hu2)(r)).margin(1e-6));
  }
  // Hyperuniform: S(0) = ∫ C d²x = 2π ∫ C(r) r dr = 0. Trapezoid to R = 20ℓ, plus the analytic tail
  // for odd α: C ≈ x^{-a}/Γ(1-a), a = α/2 + 1, x = r²/2ℓ², so ∫_R^∞ 2π r C = 2π(2ℓ²)^a R^{2-2a}/((2a-2)Γ(1-a)).
  for (double alpha : {1.0, 2.0, 4.0}) {
    s.alpha = alpha;
    const auto hu = make_covariance(s);
    const double big_r = 40.0, dr = 0.002, a = alpha / 2 + 1;
    double integral = 0;
    for (double r = dr; r < big_r; r += dr) integral += 2 * std::numbers::pi * r * (*hu)(r)*dr;
    if (alpha == 1.0)
      integral +=
          2 * std::numbers::pi * std::pow(8.0, a) * std::pow(big_r, 2 - 2 * a) / ((2 * a - 2) * std::tgamma(1 - a));
    INFO("alpha = " << alpha);
    CHECK(std::abs(integral) < 5e-3);  // against ∫|C| d²x = O(2πℓ²) = 25; the tail formula's next term is O(R^-3)
  }
  s.family = "oscillation";
  s.wavelength = 3.0;
  const auto osc = make_covariance(s);
  CHECK((*osc)(1.0) == Approx(std::exp(-1.0 / 8) * boost::math::cyl_bessel_j(0, 2 * std::numbers::pi / 3)));
  s.family = "nope";
  CHECK_THROWS_AS(make_covariance(s), InputError);
  s.family = "exponential";
  s.length = -1;
  CHECK_THROWS_WITH(make_covariance(s), Catch::Contains("--corr-length"));
}

TEST_CASE("exact GRF: sample covariance matches the target at several lags", "[stat][grf]") {
  // 300 points on a 20 x 20 wall, exponential ℓ = 3, M = 4000 realisations, 8 lags: 4σ each.
  const auto layout = random_layout(300, 20.0, 11);
  CovarianceSpec s;
  s.length = 3.0;
  const auto cov = make_covariance(s);
  const ExactGrf grf(layout.positions, *cov);
  CHECK(grf.jitter() == 0.0);
  CHECK(grf.reconstruction_error() < 1e-12);
  Rng rng = make_stream(12, 0);
  const auto pairs = pairs_at(layout.positions, {0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0});
  for (const auto& c : sample_covariances(layout.positions, *cov, pairs, 4000, [&] { return grf.sample(rng); })) {
    INFO("target " << c.target << " estimate " << c.estimate << " se " << c.stderr_);
    CHECK(std::abs(c.estimate - c.target) < 4 * c.stderr_);
  }
}

TEST_CASE("fast GRF: sample covariance matches within sampling + stated error and agrees with exact", "[stat][grf]") {
  // Same layout and lags as above, Matérn ν = 1.5 ℓ = 3 and hyperuniform α = 2 ℓ = 2; M = 4000
  // (2000 FFTs giving pairs). Band: 4σ + the method's stated covariance error.
  const auto layout = random_layout(300, 20.0, 11);
  const auto pairs = pairs_at(layout.positions, {0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0});
  for (const std::string family : {"matern", "hyperuniform"}) {
    CovarianceSpec s;
    s.family = family;
    s.length = family == "matern" ? 3.0 : 2.0;
    const auto cov = make_covariance(s);
    const FftGrf fast(layout.wall, layout.positions, *cov);
    const ExactGrf exact(layout.positions, *cov);
    INFO(family << ": stated error " << fast.stated_error() << ", torus " << fast.torus_x());
    CHECK(fast.stated_error() < 0.03);  // default spacing ℓ/8: O(h²/ℓ²) for these smooth kernels
    Rng rng = make_stream(13, 0);
    std::pair<Eigen::VectorXd, Eigen::VectorXd> two;
    int parity = 0;
    const auto fast_checks = sample_covariances(layout.positions, *cov, pairs, 4000, [&] {
      if (parity++ % 2 == 0) two = fast.sample_pair(rng);
      return parity % 2 ? two.first : two.second;
    });
    Rng rng2 = make_stream(14, 0);
    const auto exact_checks =
        sample_covariances(layout.positions, *cov, pairs, 4000, [&] { return exact.sample(rng2); });
    for (size_t k = 0; k < pairs.size(); ++k) {
      const auto& f = fast_checks[k];
      const auto& e = exact_checks[k];
      INFO("lag pair " << k << ": target " << f.target << " fast " << f.estimate << " exact " << e.estimate);
      CHECK(std::abs(f.estimate - f.target) < 4 * f.stderr_ + fast.stated_error());
      CHECK(std::abs(f.estimate - e.estimate) < 4 * std::hypot(f.stderr_, e.stderr_) + fast.stated_error());
      // The exact covariance of the interpolated field (the oracle) is within the stated error.
      const Eigen::Vector2d p = layout.positions.col(pairs[k].first), q = layout.positions.col(pairs[k].second);
      CHECK(std::abs(fast.interpolated_covariance(p, q) - f.target) <= 1.5 * fast.stated_error() + 1e-12);
    }
  }
}

TEST_CASE("fast GRF: one field per half-spectrum transform (sample) has the target covariance", "[stat][grf]") {
  // sample() builds one real field from a Hermitian half spectrum; sample_pair() (above) two from
  // a full complex one. Checked on the open 20 x 20 wall of the test above (Matérn ν = 1.5, ℓ = 3,
  // default spacing) and on a periodic 40 x 31.5 wall at spacing 0.39, whose torus is 105 x 81
  // nodes: odd along both axes, so the self-conjugate rows and columns of an even torus (which
  // the open wall's has) and their absence are both exercised. M = 4000 fields each. Band per lag:
  // 4σ of the product estimate plus the stated covariance error; a false failure has probability
  // 6.3e-5 per lag, 1e-3 for the 16 lags of this test.
  CovarianceSpec spec;
  spec.family = "matern";
  spec.length = 3.0;
  const auto cov = make_covariance(spec);
  for (const bool periodic : {false, true}) {
    auto layout = random_layout(300, 20.0, 11);
    FftGrfOptions o;
    if (periodic) {
      layout.wall = {40.0, 31.5, 1.0, true};
      layout.positions.row(0) *= 2.0;
      layout.positions.row(1) *= 31.5 / 20.0;
      o.spacing = 0.39;
    }
    const FftGrf fast(layout.wall, layout.positions, *cov, o);
    INFO((periodic ? "periodic" : "open") << " wall: torus " << fast.torus_x() << " x " << fast.torus_y()
                                          << ", stated error " << fast.stated_error());
    if (periodic) CHECK((fast.torus_x() % 2 == 1 && fast.torus_y() % 2 == 1));
    if (!periodic) CHECK((fast.torus_x() % 2 == 0 && fast.torus_y() % 2 == 0));
    CHECK(fast.stated_error() < 0.03);
    const auto pairs = pairs_at(layout.positions, {0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0});
    Rng rng = make_stream(31, periodic);
    // On the periodic wall the target is C at the minimum-image distance.
    std::vector<double> sums(pairs.size(), 0.0);
    constexpr int m = 4000;
    for (int r = 0; r < m; ++r) {
      const Eigen::VectorXd z = fast.sample(rng);
      for (size_t k = 0; k < pairs.size(); ++k) sums[k] += z[pairs[k].first] * z[pairs[k].second];
    }
    for (size_t k = 0; k < pairs.size(); ++k) {
      const Eigen::Vector2d p = layout.positions.col(pairs[k].first), q = layout.positions.col(pairs[k].second);
      const double c = (*cov)(layout.wall.separation(p, q).norm());
      const double sd = std::sqrt(((*cov)(0) * (*cov)(0) + c * c) / m);
      INFO("lag pair " << k << ": target " << c << ", estimate " << sums[k] / m << ", se " << sd);
      CHECK(std::abs(sums[k] / m - c) < 4 * sd + fast.stated_error());
    }
  }
}

TEST_CASE("periodic wall: exact and fast GRF correlate across the seam by minimum-image distance", "[stat][grf]") {
  // A 40 x 32 periodic wall (a slab's) with 300 random points plus three pairs that straddle the
  // seams: 1 apart across x = 0, 2 apart across y = 0, 1.7 apart across the corner. Matérn ν = 1.5,
  // ℓ = 3: C = 0.89, 0.68, 0.74 C(0), while the plain distances (39, 30, 49.6) give C < 1e-7, so a
  // field blind to the period fails every seam check by more than 30 standard errors (se ≈ 0.02). (On a
  // 20 x 16 wall, C(8) = 0.055 at half the period and the minimum-image kernel is not positive
  // definite: the constructor says so, and the analyser with it.)
  // M = 4000 realisations (2000 FFT pairs); 4σ + stated error per pair, as above (6 pairs).
  auto layout = random_layout(300, 32.0, 21);
  layout.wall = {40.0, 32.0, 1.0, true};
  layout.positions.row(0) *= 40.0 / 32.0;
  Eigen::Matrix2Xd seam(2, 6);
  seam << 0.4, 39.4, 7.0, 7.0, 0.5, 39.4,  //
      5.0, 5.0, 1.0, 31.0, 0.6, 31.3;
  Eigen::Matrix2Xd pts(2, layout.positions.cols() + 6);
  pts << layout.positions, seam;
  const int s0 = static_cast<int>(layout.positions.cols());
  const std::vector<std::pair<int, int>> pairs = {{s0, s0 + 1}, {s0 + 2, s0 + 3}, {s0 + 4, s0 + 5}};
  CovarianceSpec spec;
  spec.family = "matern";
  spec.length = 3.0;
  const auto cov = make_covariance(spec);
  const ExactGrf exact(pts, *cov, layout.wall);
  CHECK(exact.reconstruction_error() < 1e-12);
  const FftGrf fast(layout.wall, pts, *cov);
  INFO("torus " << fast.torus_x() << " x " << fast.torus_y() << ", stated error " << fast.stated_error());
  // The torus is the period itself: node counts times spacings give the wall's sides.
  CHECK(std::abs(fast.torus_x() * fast.spacing() - 40.0) < 1e-12);
  CHECK(std::abs(fast.torus_y() * fast.spacing_y() - 32.0) < 1e-12);
  CHECK(fast.stated_error() < 0.03);
  Rng rng = make_stream(22, 0), rng2 = make_stream(23, 0);
  std::pair<Eigen::VectorXd, Eigen::VectorXd> two;
  int parity = 0;
  std::vector<double> sf(pairs.size(), 0.0), se(pairs.size(), 0.0);
  constexpr int m = 4000;
  for (int r = 0; r < m; ++r) {
    if (parity++ % 2 == 0) two = fast.sample_pair(rng);
    const Eigen::VectorXd& zf = parity % 2 ? two.first : two.second;
    const Eigen::VectorXd ze = exact.sample(rng2);
    for (size_t k = 0; k < pairs.size(); ++k) {
      sf[k] += zf[pairs[k].first] * zf[pairs[k].second];
      se[k] += ze[pairs[k].first] * ze[pairs[k].second];
    }
  }
  for (size_t k = 0; k < pairs.size(); ++k) {
    const Eigen::Vector2d p = pts.col(pairs[k].first), q = pts.col(pairs[k].second);
    const double d = layout.wall.separation(p, q).norm(), c = (*cov)(d);
    const double sd = std::sqrt(((*cov)(0) * (*cov)(0) + c * c) / m);
    INFO("seam pair " << k << ": min-image distance " << d << ", plain " << (p - q).norm() << ", C " << c
                      << ", exact " << se[k] / m << ", fast " << sf[k] / m << ", se " << sd);
    CHECK(d < 2.1);
    CHECK(std::abs(se[k] / m - c) < 4 * sd);
    CHECK(std::abs(sf[k] / m - c) < 4 * sd + fast.stated_error());
    CHECK(std::abs(fast.interpolated_covariance(p, q) - c) <= 1.5 * fast.stated_error() + 1e-12);
  }
}

TEST_CASE("non-positive-definite covariance is reported, not returned", "[unit][grf]") {
  // dampedcos with λ = 4 < 2πℓ = 31: S(0) = 2π Re[1/s²] < 0, not positive definite in 2D.
  const auto layout = random_layout(400, 30.0, 21);
  CovarianceSpec s;
  s.family = "dampedcos";
  s.length = 5.0;
  s.wavelength = 4.0;
  const auto cov = make_covariance(s);
  CHECK_THROWS_WITH(ExactGrf(layout.positions, *cov),
                    Catch::Contains("dampedcos") && Catch::Contains("not positive definite"));
  CHECK_THROWS_AS(ExactGrf(layout.positions, *cov), NumericalError);
  CHECK_THROWS_WITH(FftGrf(layout.wall, layout.positions, *cov),
                    Catch::Contains("dampedcos") && Catch::Contains("not positive definite"));
  // λ >= 2πℓ is a valid damped oscillation with anti-correlation.
  s.wavelength = 40.0;
  const auto ok = make_covariance(s);
  CHECK((*ok)(15.0) < 0);
  CHECK_NOTHROW(ExactGrf(layout.positions, *ok));
}

TEST_CASE("fast GRF refuses a grid too coarse for the correlation length", "[unit][grf]") {
  const auto layout = random_layout(50, 20.0, 3);
  CovarianceSpec s;
  s.length = 2.0;
  const auto cov = make_covariance(s);
  FftGrfOptions o;
  o.spacing = 1.5;  // > ℓ/2
  CHECK_THROWS_WITH(FftGrf(layout.wall, layout.positions, *cov, o), Catch::Contains("--grid-spacing"));
  o.spacing = 1.0;
  CHECK_NOTHROW(FftGrf(layout.wall, layout.positions, *cov, o));
}

TEST_CASE("fast GRF is reproducible: same seed, same bytes", "[unit][grf]") {
  const auto layout = random_layout(200, 20.0, 5);
  CovarianceSpec s;
  const auto cov = make_covariance(s);
  const FftGrf fast(layout.wall, layout.positions, *cov);
  Rng a = make_stream(99, 0), b = make_stream(99, 0);
  CHECK(fast.sample(a) == fast.sample(b));
}

TEST_CASE("marginal transform produces the target marginal (KS)", "[stat][marginal]") {
  // n = 20000 iid N(0,1) through h = F⁻¹∘Φ for q-model C = 1.8; KS critical value at α = 1e-3 is
  // 1.949/√n = 0.0138 (false-failure rate 1e-3).
  auto pdf = std::make_shared<QModelPdf>(1.8);
  const GaussianMarginalMap map(pdf);
  CHECK(map.mean() == Approx(1.0).epsilon(1e-6));
  CHECK(map.variance() == Approx(1.0 / 1.8).epsilon(1e-5));
  CHECK(map.truncation_error() < 1e-3);
  for (double z : {-7.9, -3.0, -0.4, 0.0, 1.3, 4.2, 7.5})
    CHECK(map.transform(z) == Approx(map.exact_transform(z)).epsilon(1e-4));
  Rng rng = make_stream(31, 0);
  const int n = 20000;
  std::vector<double> y(n);
  boost::random::normal_distribution<double> normal;
  for (double& v : y) v = map.transform(normal(rng));
  std::sort(y.begin(), y.end());
  double ks = 0;
  for (int i = 0; i < n; ++i) {
    const double f = pdf->cdf(y[i]);
    ks = std::max({ks, f - double(i) / n, double(i + 1) / n - f});
  }
  CHECK(ks < 1.949 / std::sqrt(double(n)));
}

TEST_CASE("pre-warp map g(ρ): closed form for the uniform marginal, inverse, infeasibility", "[unit][marginal]") {
  // Y = 2Φ(Z) (uniform on [0,2]): corr = (6/π) asin(ρ/2) (Pearson 1907).
  const GaussianMarginalMap uni(std::make_shared<UniformPdf>());
  for (double rho : {-0.95, -0.5, -0.1, 0.2, 0.6, 0.9, 0.99}) {
    CHECK(uni.output_correlation(rho) == Approx(6 / std::numbers::pi * std::asin(rho / 2)).margin(2e-5));
    CHECK(uni.gaussian_correlation(uni.output_correlation(rho)) == Approx(rho).margin(1e-6));
  }
  CHECK(uni.min_correlation() == Approx(-1.0).margin(1e-4));
  // A skewed target cannot reach ρ = -1: q-model C = 1 (exponential) has g(-1) = 1 - π²/6.
  const GaussianMarginalMap expo(std::make_shared<QModelPdf>(1.0));
  CHECK(expo.min_correlation() == Approx(1 - std::numbers::pi * std::numbers::pi / 6).margin(2e-3));
  bool feasible = true;
  CHECK(expo.gaussian_correlation(-0.8, &feasible) == -1.0);
  CHECK_FALSE(feasible);
}

TEST_CASE("pre-warped GRF + marginal transform: q-model marginal with the target correlation", "[stat][grf]") {
  // Exact method on 250 points, exponential ℓ = 3 target for the *output*, q-model C = 1.8 marginal.
  // M = 3000 realisations; at 3 pairs the mean of standardised products (variance known, 1/C) with
  // its standard error from their spread; 4σ band plus the truncation error of g (1e-3).
  const auto layout = random_layout(250, 20.0, 41);
  CovarianceSpec s;
  s.length = 3.0;
  std::shared_ptr<const IsotropicCovariance> cov = make_covariance(s);
  auto pdf = std::make_shared<QModelPdf>(1.8);
  auto map = std::make_shared<GaussianMarginalMap>(pdf);
  const WarpedCovariance warped(cov, map);
  REQUIRE(warped.feasible());
  const ExactGrf grf(layout.positions, warped);
  const auto pairs = pairs_at(layout.positions, {1.0, 3.0, 6.0});
  std::vector<std::vector<double>> prod(pairs.size());
  Rng rng = make_stream(42, 0);
  const double var = 1.0 / 1.8;
  const int m = 3000;
  for (int r = 0; r < m; ++r) {
    const Eigen::VectorXd z = grf.sample(rng);
    for (size_t k = 0; k < pairs.size(); ++k)
      prod[k].push_back((map->transform(z[pairs[k].first]) - 1) * (map->transform(z[pairs[k].second]) - 1) / var);
  }
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double target = (*cov)((layout.positions.col(pairs[k].first) - layout.positions.col(pairs[k].second)).norm());
    double mean = 0, sq = 0;
    for (double v : prod[k]) mean += v / m;
    for (double v : prod[k]) sq += (v - mean) * (v - mean) / (m - 1);
    INFO("target " << target << " estimate " << mean << " gaussian "
                   << warped((layout.positions.col(pairs[k].first) - layout.positions.col(pairs[k].second)).norm()));
    CHECK(std::abs(mean - target) < 4 * std::sqrt(sq / m) + 1e-3);
  }
}

TEST_CASE("GRF generator: metadata reports target, pre-warped and achieved correlation", "[unit][grf]") {
  const auto layout = random_layout(250, 20.0, 41);
  CovarianceSpec s;
  s.length = 3.0;
  GrfOptions o;
  o.method = "exact";
  o.marginal = std::make_shared<QModelPdf>(1.8);
  const GrfGenerator gen(make_covariance(s), o);
  Rng rng = make_stream(43, 0);
  const WallForceField out = gen.sample(layout, rng);
  CHECK(out.provenance.source == "grf");
  const auto& p = out.provenance.parameters;
  REQUIRE(p.count("corr_at_3_achieved") == 1);
  CHECK(std::stod(p.at("corr_at_3_target")) == Approx(std::exp(-1.0)).epsilon(1e-5));
  CHECK(std::stod(p.at("corr_at_3_achieved")) == Approx(std::exp(-1.0)).margin(2e-3));
  CHECK(std::stod(p.at("corr_at_3_gaussian")) > std::exp(-1.0));  // the transform weakens correlation
  CHECK(p.at("jitter") == "0");
  CHECK((out.forces.array() >= 0).all());
  CHECK(out.positions == layout.positions);
  // Empirical marginal (no PDF given): the output's forces come from the layout's range.
  o.marginal = nullptr;
  o.method = "fast";
  const WallForceField emp = GrfGenerator(make_covariance(s), o).sample(layout, rng);
  CHECK(emp.forces.minCoeff() >= layout.forces.minCoeff() - 1e-12);
  CHECK(emp.forces.maxCoeff() <= layout.forces.maxCoeff() + 1e-12);
}

TEST_CASE("GRF generator reports an infeasible target correlation", "[unit][grf]") {
  // Bessel-ring oscillation: min ρ ≈ -0.40 near r = 0.61λ; q-model C = 1 reaches only 1 - π²/6 = -0.64…
  // so pick C = 0.25 (g(-1) much closer to 0) to make -0.4 unreachable.
  const auto layout = random_layout(200, 20.0, 51);
  CovarianceSpec s;
  s.family = "oscillation";
  s.length = 50.0;
  s.wavelength = 4.0;
  GrfOptions o;
  o.method = "exact";
  o.marginal = std::make_shared<QModelPdf>(0.25);
  const GrfGenerator gen(make_covariance(s), o);
  Rng rng = make_stream(52, 0);
  CHECK_THROWS_WITH(gen.sample(layout, rng), Catch::Contains("infeasible"));
}

TEST_CASE("empirical marginal: interpolated sorted forces", "[unit][marginal]") {
  Eigen::VectorXd f(5);
  f << 3.0, 1.0, 2.0, 0.0, 4.0;
  const EmpiricalPdf e(f, "test");
  CHECK(e.quantile(0.0) == 0.0);
  CHECK(e.quantile(0.5) == 2.0);
  CHECK(e.quantile(0.625) == Approx(2.5));
  CHECK(e.cdf(2.5) == Approx(0.625));
  CHECK(e.mean() == Approx(2.0));
  CHECK(e.second_moment() == Approx(4.0 + 16.0 / 12.0));  // uniform on [0, 4]
  CHECK(e.pdf(1.7) == Approx(0.25));
  Eigen::VectorXd same = Eigen::VectorXd::Constant(4, 1.0);
  CHECK_THROWS_AS(EmpiricalPdf(same, "flat"), InputError);
}

TEST_CASE("GRF with --match: C(r) of a field with known correlation is recovered and reproduced", "[stat][grf]") {
  // A Gaussian-copula field (exponential ℓ = 3 output correlation, q-model C = 1.8 marginal, fast
  // method at h = ℓ/12) on 3000 points over 100 x 100. One field holds ≈ A/(2πℓ²) = 180 independent patches,
  // so a binned correlation estimate at r ≈ ℓ has standard error ≈ 1/√180 ≈ 0.075 (measured spread
  // of such estimates); the 0.25 band is > 3σ, false-failure rate < 3e-3 per lag, 2 lags checked.
  CovarianceSpec s;
  s.length = 3.0;
  const WallForceField field = copula_field(s, true, 61, 62);
  Rng rng = make_stream(63, 0);
  const CorrelationOptions c = match_bins();
  const auto tab = matched_covariance(field, c, "field", "tabulated");
  CHECK((*tab)(0.0) == 1.0);
  CHECK((*tab)(15.0) == 0.0);
  for (double r : {1.75, 3.25}) {
    INFO("r = " << r << ": tabulated " << (*tab)(r) << ", target " << std::exp(-r / 3));
    CHECK(std::abs((*tab)(r)-std::exp(-r / 3)) < 0.25);
  }
  // The exponential fit: no nugget in the truth, so a ≈ 1 and ℓ ≈ 3 (tolerances: the same 0.25 on
  // ρ at the two lags, which is what the fit is judged by).
  const auto matched = matched_covariance(field, c, "field");
  CHECK((*matched)(0.0) == Approx(1.0));
  for (double r : {1.75, 3.25}) {
    INFO("r = " << r << ": matched " << (*matched)(r) << ", target " << std::exp(-r / 3));
    CHECK(std::abs((*matched)(r)-std::exp(-r / 3)) < 0.25);
  }
  // The matched surrogate runs on the same positions with the field's empirical marginal.
  GrfOptions m;
  m.marginal = std::make_shared<EmpiricalPdf>(field.forces, "field");
  const WallForceField sur = GrfGenerator(matched, m).sample(field, rng);
  CHECK(sur.positions == field.positions);
  CHECK(sur.forces.minCoeff() >= field.forces.minCoeff());
  CHECK(sur.forces.maxCoeff() <= field.forces.maxCoeff());
  CHECK(sur.forces.mean() == Approx(field.forces.mean()).epsilon(0.15));
}

// The wavelength bound of models/grf_match.h. On the N = 8000 cube's walls x1 and z1 (tests/data,
// the interval model's options: 0.5 r_max bins to 10 r_max, Gaussian level, empirical marginal)
// the fit before the bound took λ = 0.5 r_max, the end of its grid, which the 0.5 r_max bins alias.
// Exact checks: every oscillation the fit returns has λ >= 2 bins, at two bin widths.
TEST_CASE("GRF with --match: no oscillation shorter than the bins' Nyquist wavelength", "[unit][grf]") {
  for (const char* wall : {"x1", "z1"}) {
    const auto field = read_field_csvs({std::string(GRANFORCE_TEST_DATA) + "/cube8000/wall-" + wall + ".csv"})[0];
    const GaussianMarginalMap map(std::make_shared<EmpiricalPdf>(field.forces, "wall"));
    for (double bin : {0.5, 0.25}) {
      CorrelationOptions c;
      c.corr_bin = bin;
      c.corr_max = 10;
      c.r_max_cells = 0;
      for (const char* family : {"auto", "oscillation"}) {
        MatchedFit fit;
        matched_covariance(field, c, wall, family, &fit, &map);
        INFO(wall << ", bin " << bin << ", " << family << ": " << fit.family << " l = " << fit.length
                  << " lambda = " << fit.wavelength);
        if (fit.family == "oscillation") CHECK(fit.wavelength >= 2 * bin * field.wall.r_max * (1 - 1e-12));
      }
    }
  }
}

TEST_CASE("GRF with --match: an anti-correlated field is matched by a family with a negative lobe", "[stat][grf]") {
  // Gaussian field with correlation exp(-r²/18) J0(2π r/4) (ℓ = 3, λ = 4: ρ_Z = -0.29 at r = 2.5),
  // q-model marginal without pre-warping, so the output's correlation is g(ρ_Z) (the marginal map);
  // fast method at h = 0.25, 3000 points over 100 x 100 (seed 81). As above, a bin's ρ̂ has a
  // standard error ≈ 0.075, and the fit pools ~20 bins, so 0.2 at the three lags is > 2.7σ of a
  // single bin (false-failure rate < 1e-2 for the three together, less since the fit averages).
  CovarianceSpec s;
  s.family = "oscillation";
  s.length = 3.0;
  s.wavelength = 4.0;
  const auto gauss = make_covariance(s);
  const GaussianMarginalMap map(std::make_shared<QModelPdf>(1.8));
  auto truth = [&](double r) { return map.output_correlation((*gauss)(r)); };
  const WallForceField field = copula_field(s, false, 81, 82);
  const CorrelationOptions c = match_bins();
  MatchedFit fit;
  const auto matched = matched_covariance(field, c, "field", "auto", &fit);
  INFO("chosen " << fit.family << " a = " << fit.amplitude << " l = " << fit.length << " lambda = " << fit.wavelength
                 << " chi2/dof = " << fit.chi2_per_dof);
  CHECK(fit.family != "exponential");
  CHECK((*matched)(2.5) < 0.0);
  // The search's closed-form shapes are the families of grf_covariance.h: the built covariance
  // is a g(r) with the reported a, ℓ, λ.
  CovarianceSpec chosen;
  chosen.family = fit.family;
  chosen.length = fit.length;
  chosen.wavelength = fit.wavelength > 0 ? fit.wavelength : chosen.wavelength;
  chosen.alpha = 2.0;
  const auto shape = make_covariance(chosen);
  for (double r : {0.7, 1.9, 4.1})
    CHECK((*matched)(r) == Approx(fit.amplitude * (*shape)(r) / (*shape)(0.0)).epsilon(1e-6));
  for (double r : {1.25, 2.5, 3.75}) {
    INFO("r = " << r << ": matched " << (*matched)(r) << ", target " << truth(r));
    CHECK(std::abs((*matched)(r)-truth(r)) < 0.2);
  }
  // At the Gaussian level the fit recovers the Gaussian field's own correlation.
  MatchedFit gfit;
  const auto zlevel = matched_covariance(field, c, "field", "auto", &gfit, &map);
  CHECK(gfit.gaussian_level);
  for (double r : {1.25, 2.5, 3.75}) {
    INFO("r = " << r << ": Gaussian-level match " << (*zlevel)(r) << ", Gaussian truth " << (*gauss)(r));
    CHECK(std::abs((*zlevel)(r) - (*gauss)(r)) < 0.2);
  }
  // A fit restricted to the exponential family cannot follow the lobe: its amplitude is clamped
  // at 0 or it misses ρ(2.5) by far more.
  try {
    const auto e = matched_covariance(field, c, "field", "exponential");
    CHECK(std::abs((*e)(2.5) - truth(2.5)) > 0.2);
  } catch (const InputError&) {
    SUCCEED("exponential fit has no positive amplitude");
  }
  CHECK_THROWS_AS(matched_covariance(field, c, "field", "spline"), InputError);
}

TEST_CASE("nugget covariance: exact and fast methods put the nugget on the points only", "[stat][grf]") {
  // 0.6 exp(-r/3) + nugget 0.4 on 300 points; M = 4000 realisations each, 5 lags, 4σ (+ stated
  // error for the fast method): whole-test false-failure rate < 1e-3.
  const auto layout = random_layout(300, 20.0, 71);
  CovarianceSpec s;
  s.length = 3.0;
  s.variance = 0.6;
  const NuggetCovariance cov(make_covariance(s), 0.4, "test-nugget");
  CHECK(cov(0.0) == Approx(1.0));
  CHECK(cov(1e-9) == Approx(0.6));
  const auto pairs = pairs_at(layout.positions, {0.0, 0.5, 2.0, 5.0, 9.0});
  const ExactGrf exact(layout.positions, cov);
  const FftGrf fast(layout.wall, layout.positions, cov);
  Rng a = make_stream(72, 0), b = make_stream(73, 0);
  const auto e = sample_covariances(layout.positions, cov, pairs, 4000, [&] { return exact.sample(a); });
  const auto f = sample_covariances(layout.positions, cov, pairs, 4000, [&] { return fast.sample(b); });
  for (size_t k = 0; k < pairs.size(); ++k) {
    INFO("pair " << k << ": target " << e[k].target << " exact " << e[k].estimate << " fast " << f[k].estimate);
    CHECK(std::abs(e[k].estimate - e[k].target) < 4 * e[k].stderr_);
    CHECK(std::abs(f[k].estimate - f[k].target) < 4 * f[k].stderr_ + fast.stated_error());
  }
}
