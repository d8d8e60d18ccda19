// Mirror test of src/pressure_cells and src/cell_statistics: a hand-built wall, the fast pass against
// the naive scan, and the compound-sum variance of iid forces in independent cells.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "tests/poisson_wall.h"
#include "src/cell_statistics.h"
#include "src/errors.h"
#include "src/rng.h"
#include "src/sample_statistics.h"

using namespace granforce;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Four contacts in the middle of a 20 x 20 wall and one near a corner (never a centre for R_max = 5).
WallForceField hand_field() {
  WallForceField f;
  f.wall = {20, 20, 1};
  f.positions.resize(2, 5);
  f.positions << 10, 11, 10, 13, 1,  //
      10, 10, 12, 14, 1;
  f.forces.resize(5);
  f.forces << 1, 2, 3, 4, 5;
  f.radii = Eigen::VectorXd::Constant(5, 1.0);
  return f;
}

// Poisson points with iid uniform [0, 2] forces.
}  // namespace

TEST_CASE("hand-built wall: P_j, n_j and delta at several R", "[unit][cells]") {
  CellOptions opt;
  opt.r_min = 1;
  opt.r_max = 5;
  opt.r_step = 1;
  const auto s = sample_pressure_cells({hand_field()}, opt);
  REQUIRE(s.r_star == std::vector<double>{1, 2, 3, 4, 5});
  REQUIRE(s.pressure.rows() == 4);  // the corner contact is no centre
  // Hand-computed sums and counts (distances AB=1, AC=2, AD=5, BC=2.24, BD=4.47, CD=3.61).
  const double sum_r1[] = {3, 3, 3, 4}, n_r1[] = {2, 2, 1, 1};
  const double sum_r2[] = {6, 3, 4, 4}, n_r2[] = {3, 2, 2, 1};
  for (int c = 0; c < 4; ++c) {
    CHECK(s.count(c, 0) == n_r1[c]);
    CHECK(s.pressure(c, 0) == Approx(sum_r1[c] / kPi).epsilon(1e-14));
    CHECK(s.count(c, 1) == n_r2[c]);
    CHECK(s.pressure(c, 1) == Approx(sum_r2[c] / (4 * kPi)).epsilon(1e-14));
    CHECK(s.count(c, 4) == 4);  // R = 5 holds all four (AD = 5 exactly: the boundary is inside)
    CHECK(s.pressure(c, 4) == Approx(10 / (25 * kPi)).epsilon(1e-14));
  }
  const auto st = radius_statistics(s, s.used, 0.0, 3.0, std::sqrt(2.0));
  CHECK(st[0].mu_p == Approx(13 / (4 * kPi)));
  CHECK(st[0].delta_alpha == Approx(0.5 / kPi));  // half the range (alpha = 0)
  CHECK(st[1].delta_alpha == Approx(1.5 / (4 * kPi)));
  CHECK(st[1].mean_n == Approx(2.0));
  CHECK(st[4].delta_alpha == Approx(0.0).margin(1e-15));
  CHECK(st[4].sigma_p == Approx(0.0).margin(1e-15));
  // Central 1 - alpha interval with type-7 quantiles: R = 2, values {6,3,4,4}/(4 pi), alpha = 0.5:
  // q(0.25) = 3.75, q(0.75) = 4.5 -> half-width 0.375 / (4 pi).
  const auto st50 = radius_statistics(s, s.used, 0.5, 3.0, std::sqrt(2.0));
  CHECK(st50[1].delta_alpha == Approx(0.375 / (4 * kPi)));
}

TEST_CASE("R_max beyond the wall's reach is an error naming the largest allowed R_max", "[unit][cells]") {
  CellOptions opt;
  opt.r_min = 1;
  opt.r_max = 10.5;
  try {
    sample_pressure_cells({hand_field()}, opt);
    FAIL("no error");
  } catch (const InputError& e) {
    // The deepest contact is (10, 10), 10 from every edge.
    CHECK_THAT(e.what(), Catch::Contains("largest R_max these walls allow is 10"));
  }
  opt.r_max = 10;
  CHECK(sample_pressure_cells({hand_field()}, opt).pressure.rows() == 1);
}

TEST_CASE("all radii from one sorted pass equal the naive per-R scan", "[unit][cells]") {
  const std::vector<WallForceField> walls = {granforce::testing::poisson_wall(40, 500, 3),
                                             granforce::testing::poisson_wall(40, 450, 4)};
  CellOptions opt;
  opt.r_min = 0.5;
  opt.r_max = 8;
  opt.r_step = 0.25;
  const auto fast = sample_pressure_cells(walls, opt);
  const auto slow = sample_pressure_cells_naive(walls, opt);
  REQUIRE(fast.pressure.rows() == slow.pressure.rows());
  CHECK((fast.count.array() == slow.count.array()).all());
  // Sums differ only in summation order.
  CHECK(((fast.pressure - slow.pressure).array().abs() <= 1e-12 * slow.pressure.array().abs().max(1e-300)).all());
}

TEST_CASE("independent cells do not overlap and have equal size at every R", "[unit][cells]") {
  CellOptions opt;
  opt.r_min = 1;
  opt.r_max = 6;
  opt.r_step = 1;
  opt.cells = CellEstimator::independent;
  const auto s = sample_pressure_cells({granforce::testing::poisson_wall(60, 1000, 5)}, opt);
  for (size_t k = 0; k < s.r_star.size(); ++k) {
    CHECK(s.used[k].size() == s.used.back().size());
    for (size_t a = 0; a < s.used[k].size(); ++a)
      for (size_t b = a + 1; b < s.used[k].size(); ++b)
        CHECK((s.centre.col(s.used[k][a]) - s.centre.col(s.used[k][b])).norm() >= 2 * s.r_star[k]);
  }
  CHECK(s.used.back().size() >= 5);
}

TEST_CASE("iid forces in independent cells: sigma_P^2 = (<n> Var f + Var n <f>^2) / (pi R^2)^2", "[stat][cells]") {
  // Seeds 11..15, five 200 x 200 walls of 12000 Poisson contacts, R* = 4 only: m ~ 1900 independent
  // cells. The sample variance of m iid values has relative standard error sqrt((kappa - 1) / m),
  // kappa the kurtosis of P (measured below). Tolerance 4 standard errors: false-failure rate
  // 6e-5 for a Gaussian estimate (the compound prediction uses the same cells' <n> and Var n, whose
  // own error is smaller and partly cancels).
  std::vector<WallForceField> walls;
  for (std::uint64_t s = 11; s <= 15; ++s) walls.push_back(granforce::testing::poisson_wall(200, 12000, s));
  AnalysisOptions opt;
  opt.cells.r_min = opt.cells.r_max = 4;
  opt.cells.r_step = 1;
  opt.cells.cells = CellEstimator::independent;
  const auto s = sample_pressure_cells(walls, opt.cells);
  const double mean_f = 1.0, sigma_f = 2.0 / std::sqrt(12.0);  // uniform [0, 2], exact
  const auto st = radius_statistics(s, s.used, 0.0, mean_f, sigma_f);
  const double m = static_cast<double>(st[0].cells);
  REQUIRE(m > 1000);
  double m4 = 0;
  for (int c : s.used[0]) m4 += std::pow(s.pressure(c, 0) - st[0].mu_p, 4);
  const double kappa = m4 / m / std::pow(st[0].sigma_p, 4);
  const double rel_se = std::sqrt((kappa - 1) / m);
  const double ratio = std::pow(st[0].sigma_p / st[0].compound_sigma_p, 2);
  INFO("m = " << m << ", kappa = " << kappa << ", sigma^2 ratio = " << ratio << ", rel. s.e. = " << rel_se);
  CHECK(std::abs(ratio - 1) < 4 * rel_se);
}

TEST_CASE("sample statistics: half-widths and the expected Gaussian maximum", "[unit][stats]") {
  std::vector<double> v = {5, 1, 3, 2, 4};
  CHECK(central_half_width(v, 0.0) == 2.0);
  v = {5, 1, 3, 2, 4};
  CHECK(central_half_width(v, 0.5) == Approx(1.0));  // q(0.75) = 4, q(0.25) = 2
  CHECK(expected_normal_maximum(1) == 0.0);
  CHECK(expected_normal_maximum(2) == Approx(1 / std::sqrt(kPi)).epsilon(1e-9));
  CHECK(expected_normal_maximum(3) == Approx(1.5 / std::sqrt(kPi)).epsilon(1e-9));
}

TEST_CASE("sample statistics: type-7 quantiles, with infinite values as limits", "[unit][stats]") {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> v = {4, 1, 3, 2};
  CHECK(quantile_inplace(v, 0.5) == Approx(2.5));  // h = 1.5: between 2 and 3
  v = {4, 1, 3, 2};
  CHECK(quantile_inplace(v, 1.0 / 3) == 2.0);  // h = 1 exactly: the second value
  v = {1, 2, inf, inf};
  CHECK(quantile_inplace(v, 0.5) == inf);  // between 2 and +inf
  v = {1, 2, inf, inf};
  CHECK(quantile_inplace(v, 1.0) == inf);  // between two +inf: +inf, not NaN
  v = {1, 2, 3, inf};
  CHECK(quantile_inplace(v, 0.5) == Approx(2.5));  // an infinite tail leaves the middle alone
}
