// src/cell_variance_sources.h: the split of a cell's variance into geometry, own, correlation and
// coupling, against a direct count, in its limits (constant forces; forces independent of the
// positions) and for load sharing.
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <vector>

#include "models/null_ensembles.h"
#include "src/cell_variance_sources.h"
#include "src/rng.h"
#include "tests/poisson_wall.h"

using namespace granforce;

namespace {

CellOptions grid(double r_max) {
  CellOptions o;
  o.r_min = 1;
  o.r_max = r_max;
  o.r_step = 1;
  return o;
}

double min_image(double d, double l) { return d - l * std::round(d / l); }

// Every contact's count and force sum within R (minimum image; every contact a centre).
void direct_cells(const WallForceField& w, const Eigen::VectorXd& f, double r, std::vector<double>& n,
                  std::vector<double>& s, std::vector<double>& g_sum, std::vector<double>& g2_sum) {
  const long m = w.size();
  const double mu = f.mean();
  n.assign(m, 0);
  s.assign(m, 0);
  g_sum.assign(m, 0);
  g2_sum.assign(m, 0);
  for (long c = 0; c < m; ++c)
    for (long i = 0; i < m; ++i) {
      const double dx = min_image(w.positions(0, i) - w.positions(0, c), w.wall.lx);
      const double dy = min_image(w.positions(1, i) - w.positions(1, c), w.wall.ly);
      if (std::hypot(dx, dy) > r) continue;
      n[c] += 1;
      s[c] += f[i];
      g_sum[c] += f[i] - mu;
      g2_sum[c] += (f[i] - mu) * (f[i] - mu);
    }
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
double variance(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return s / v.size();
}
double covariance(const std::vector<double>& a, const std::vector<double>& b) {
  const double ma = mean(a), mb = mean(b);
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - ma) * (b[i] - mb);
  return s / a.size();
}

}  // namespace

TEST_CASE("variance sources: the terms add up to var(S) and match a direct count", "[unit]") {
  const auto w = testing::poisson_wall(20, 300, 3, /*periodic=*/true);
  const CellVarianceSources cv(w, grid(5));
  const auto terms = cv.decompose(w.forces);
  REQUIRE(terms.size() == 5);
  const double mu = w.forces.mean();
  for (const auto& v : terms) {
    std::vector<double> n, s, g, g2;
    direct_cells(w, w.forces, v.r_star, n, s, g, g2);
    const double a2 = std::pow(M_PI * v.r_star * v.r_star, 2);
    std::vector<double> mun(n.size());
    for (size_t c = 0; c < n.size(); ++c) mun[c] = mu * n[c];
    // Sums in another order: agreement to rounding (relative 1e-9 of the largest term).
    const double tol = 1e-9 * variance(mun) / a2;
    CHECK(v.cells == 300);
    CHECK(v.mean_count == Approx(mean(n)).epsilon(1e-12));
    CHECK(v.total == Approx(variance(s) / a2).margin(tol));
    CHECK(v.geometry == Approx(variance(mun) / a2).margin(tol));
    CHECK(v.own == Approx(mean(g2) / a2).margin(tol));
    CHECK(v.coupling == Approx(2 * covariance(mun, g) / a2).margin(tol));
    CHECK(v.total == Approx(v.geometry + v.own + v.correlation + v.coupling - v.offset).margin(tol));
  }
}

TEST_CASE("variance sources: with every force at the mean, all of the variance is geometry", "[unit]") {
  auto w = testing::poisson_wall(20, 300, 4, true);
  w.forces.setConstant(2.5);
  for (const auto& v : CellVarianceSources(w, grid(5)).decompose(w.forces)) {
    REQUIRE(v.geometry > 0);
    CHECK(v.total == Approx(v.geometry).epsilon(1e-9));
    CHECK(std::abs(v.own) < 1e-12 * v.geometry);
    CHECK(std::abs(v.correlation) < 1e-9 * v.geometry);
    CHECK(std::abs(v.coupling) < 1e-9 * v.geometry);
  }
}

TEST_CASE("variance sources: shuffled forces have no coupling, and only the fixed total's correlation",
          "[stat]") {
  // 200 shuffles (the null of models/null_ensembles.h, stream (11, k)) of a Poisson wall's iid
  // forces. A permutation keeps the wall's N forces, so E g_i = 0 (coupling 0 in expectation) and
  // E g_i g_j = -s²/(N - 1) for i != j (s² = Σ g² / N): the correlation term is
  // -s² E_c[n (n - 1)] / (N - 1) / (π R²)² in expectation, the fixed total's. Each check allows 4
  // standard errors of the mean over the 200 (the sd measured from them), so a correct split fails
  // it with probability about 6e-5 per check (normal tails; 10 checks: 6e-4).
  const auto w = testing::poisson_wall(25, 400, 5, true);
  const CellVarianceSources cv(w, grid(5));
  const auto shuffle = null_ensemble_factory("shuffle")({w});
  const int reps = 200;
  const double big_n = static_cast<double>(w.size());
  const double s2 = (w.forces.array() - w.forces.mean()).square().mean();
  std::vector<std::vector<double>> coupling(5), correlation(5);
  for (int k = 0; k < reps; ++k) {
    Rng rng = make_stream(11, static_cast<std::uint64_t>(k));
    const auto terms = cv.decompose(shuffle->draw(rng).at(0));
    for (size_t r = 0; r < terms.size(); ++r) {
      coupling[r].push_back(terms[r].coupling);
      correlation[r].push_back(terms[r].correlation);
    }
  }
  for (size_t r = 0; r < 5; ++r) {
    const double radius = static_cast<double>(r + 1);
    INFO("R* = " << radius);
    std::vector<double> n, s, g, g2, pairs;
    direct_cells(w, w.forces, radius, n, s, g, g2);
    for (double x : n) pairs.push_back(x * (x - 1));
    const double expected = -s2 * mean(pairs) / (big_n - 1) / std::pow(M_PI * radius * radius, 2);
    CHECK(std::abs(mean(coupling[r])) < 4 * std::sqrt(variance(coupling[r]) / reps));
    CHECK(std::abs(mean(correlation[r]) - expected) < 4 * std::sqrt(variance(correlation[r]) / reps));
  }
}

TEST_CASE("variance sources: load sharing (f = 1 / own count) puts a cell below its geometric floor", "[unit]") {
  // f_i = 1 / n_i(R) with n_i the count around contact i: a cell's sum is Σ 1/n_i ≈ 1 whatever its
  // count, because neighbouring contacts' disks share most of their contacts. So var(S) is far
  // below var(μ n) (0.28 of it at this seed), and the coupling term carries the difference
  // (negative). Forces independent of the positions cannot go below var(μ n) in expectation, so
  // half of it is a bound such forces would not pass.
  auto w = testing::poisson_wall(30, 900, 6, true);
  const double r = 4;
  std::vector<double> n, s, g, g2;
  direct_cells(w, w.forces, r, n, s, g, g2);
  for (long i = 0; i < w.size(); ++i) w.forces[i] = 1.0 / n[static_cast<size_t>(i)];
  const auto terms = CellVarianceSources(w, grid(r)).decompose(w.forces);
  const auto& v = terms.back();
  REQUIRE(v.r_star == Approx(r));
  CHECK(v.coupling < 0);
  CHECK(v.total < 0.5 * v.geometry);
}
