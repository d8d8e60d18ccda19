// Coverage of the analyser's exponent intervals and size of its null test, on the study set-up:
// six walls of L = 28.45 r_max (the N = 8000 DEM cube's wall), RSA positions (radius ratio 2),
// R* 1-6 step 0.25, α = 0, both estimators, the default 200 interval realisations
// (src/cell_statistics.h). The positions are fixed and the forces redrawn each repetition: the
// intervals are statements about force fields on given positions, as every comparison in granforce is.
//
// Truth: the estimator's own expectation on that set-up, from kTruthReps further point estimates
// (its Monte Carlo error, sd/√2000 ≈ 0.02 sd, moves a 95 % coverage by < 0.1 %): E[t] for t, and
// s* = 1/E[b] for s = 1/b (s itself has no mean where b's law reaches 0; src/cell_statistics.h).
//
// Tolerance. Over R repetitions the coverage of a correct interval is Binomial(R, 0.95)/R with
// sd = sqrt(0.95·0.05/R) = 1.26 % at R = 300. The acceptance band 95 % ± 4 % is 3.2 sd wide on
// either side: a false failure with probability 0.0016 per check, 0.013 for the eight checks that
// CI runs (2 exponents × 2 estimators × 2 truths).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "models/force_pdfs.h"
#include "models/grf_covariance.h"
#include "models/grf_generator.h"
#include "models/iid_generators.h"
#include "models/null_ensembles.h"
#include "tests/correlated_grf.h"
#include "study_support/study_walls.h"
#include "src/cell_statistics.h"

using namespace granforce;

namespace {

constexpr double kWall = 28.45;
constexpr double kPeriodicWall = 40.0;
constexpr int kTruthReps = 2000;

int repetitions() {
  const char* e = std::getenv("GRANFORCE_COVERAGE_REPS");  // exploration only; the test's R is 300
  return e ? std::atoi(e) : 300;
}

std::shared_ptr<const ForceFieldGenerator> truth(const std::string& which) {
  ForcePdfOptions po;
  if (which == "iid") return std::make_shared<IidForceGenerator>(make_force_pdf("uniform", po));
  // Correlated: exponential C(r), ℓ = 2 r_max, q-model marginal (C = 1.8), exact Cholesky.
  return testing::correlated_qmodel_grf(2.0);
}

std::vector<WallForceField> draw(const std::vector<WallForceField>& layout, const ForceFieldGenerator& g,
                                 std::uint64_t seed, std::uint64_t rep) {
  std::vector<WallForceField> out;
  for (size_t w = 0; w < layout.size(); ++w) {
    Rng rng = make_stream(seed, (rep << 8) | w);
    out.push_back(g.sample(layout[w], rng));
  }
  return out;
}

AnalysisOptions options(CellEstimator est, double alpha, bool intervals, double r_max = 6, long cap = 0) {
  AnalysisOptions o;
  o.cells.max_cells_per_wall = cap;
  o.cells.r_min = 1;
  o.cells.r_max = r_max;
  o.cells.r_step = 0.25;
  o.cells.cells = est;
  o.alpha = alpha;
  o.bootstrap = intervals ? 200 : 0;
  if (intervals) {
    const char* m = std::getenv("GRANFORCE_COVERAGE_MODEL");  // exploration only
    o.interval_model = m ? null_ensemble_factory(m) : interval_model_factory();
  }
  return o;
}

struct Expectation {
  double s = 0, t = 0, s_se = 0, t_se = 0;
  double s_star = 0;  // 1/E[b], b = 1/s the slope of ln δ on ln <n>: the target of s's interval
};

Expectation expectation(const std::vector<WallForceField>& layout, const ForceFieldGenerator& g, CellEstimator est,
                        double alpha, std::uint64_t seed, double r_max = 6, long cap = 0) {
  std::vector<double> s(kTruthReps), t(kTruthReps);
  const AnalysisOptions o = options(est, alpha, false, r_max, cap);
#pragma omp parallel for schedule(dynamic)
  for (int r = 0; r < kTruthReps; ++r) {
    const auto a = analyse_pressure_cells(draw(layout, g, seed + 1, static_cast<std::uint64_t>(r)), o);
    s[r] = a.n_delta.value;
    t[r] = a.sigma_r.value;
  }
  Expectation e;
  double b = 0;
  for (int r = 0; r < kTruthReps; ++r) {
    e.s += s[r] / kTruthReps;
    e.t += t[r] / kTruthReps;
    b += 1.0 / s[r] / kTruthReps;
  }
  e.s_star = 1.0 / b;
  double vs = 0, vt = 0;
  for (int r = 0; r < kTruthReps; ++r) {
    vs += (s[r] - e.s) * (s[r] - e.s);
    vt += (t[r] - e.t) * (t[r] - e.t);
  }
  e.s_se = std::sqrt(vs / (kTruthReps - 1) / kTruthReps);
  e.t_se = std::sqrt(vt / (kTruthReps - 1) / kTruthReps);
  return e;
}

// cap: CellOptions::max_cells_per_wall (0: every centre). The truth is taken with the same cap,
// so it is the capped estimator's own expectation, as the intervals' target must be.
void check_coverage(const std::string& which, CellEstimator est, bool periodic = false, long cap = 0) {
  // Periodic: the slab's case (two edgeless walls, every contact a centre, R* up to 10), on RSA
  // positions of two 40 x 40 walls taken as periodic (their seams keep RSA's empty strip of one
  // r_min, which the truth sees too); the truth's GRF and the interval model's are minimum-image.
  auto layout = periodic ? rsa_walls(kPeriodicWall, kPeriodicWall, 2, 20261220) : rsa_walls(kWall, kWall, 6, 20261216);
  for (auto& w : layout) w.wall.periodic = periodic;
  const auto g = truth(which);
  const double r_max = periodic ? 10 : 6;
  const Expectation e = expectation(layout, *g, est, 0, 7, r_max, cap);
  const int reps = repetitions();
  int cover_s = 0, cover_t = 0;
  double sd_s = 0, sd_t = 0;  // mean interval-model sd, against the true sd sqrt(kTruthReps)·se
  const AnalysisOptions o = options(est, 0, true, r_max, cap);
  long cells = 0, centres = 0;
  for (int r = 0; r < reps; ++r) {
    const auto a = analyse_pressure_cells(draw(layout, *g, 11, static_cast<std::uint64_t>(r)), o);
    REQUIRE(a.n_delta.has_interval);
    cells = a.cells_used, centres = a.centres;
    cover_s += a.n_delta.ci_low <= e.s_star && e.s_star <= a.n_delta.ci_high;
    cover_t += a.sigma_r.ci_low <= e.t && e.t <= a.sigma_r.ci_high;
    sd_s += a.n_delta.model_stderr / reps;
    sd_t += a.sigma_r.model_stderr / reps;
  }
  const double cs = static_cast<double>(cover_s) / reps, ct = static_cast<double>(cover_t) / reps;
  std::printf(
      "coverage %s %s: s* = 1/E[b] = %.4f covered %.3f (mean s %.4f); E[t] = %.4f ± %.4f covered %.3f "
      "(sd true %.4f, model %.4f); %d repetitions%s; %ld cells of %ld centres\n",
      which.c_str(), to_string(est).c_str(), e.s_star, cs, e.s, e.t, e.t_se, ct, e.t_se * std::sqrt(kTruthReps), sd_t,
      reps, periodic ? " (periodic)" : "", cells, centres);
  if (cap > 0) REQUIRE(cells < centres);  // the cap binds: this is the capped set-up
  (void)sd_s;
  CHECK(std::abs(cs - 0.95) <= 0.04);
  CHECK(std::abs(ct - 0.95) <= 0.04);
}

}  // namespace

TEST_CASE("interval coverage of iid forces with paper cells", "[slow][stat]") {
  check_coverage("iid", CellEstimator::paper);
}
TEST_CASE("interval coverage of iid forces with independent cells", "[slow][stat]") {
  check_coverage("iid", CellEstimator::independent);
}
TEST_CASE("interval coverage of a correlated GRF with paper cells", "[slow][stat]") {
  check_coverage("grf", CellEstimator::paper);
}
TEST_CASE("interval coverage of a correlated GRF with independent cells", "[slow][stat]") {
  check_coverage("grf", CellEstimator::independent);
}
// The slab's case, hidden (run by name: `test_interval_coverage "[.periodic]"`): it took 18 min
// here beside a CI run, and CI has no room for it; its measured
// coverage is in README ("The interval"): 93.7 % for s, 94.0 % for t, 300 repetitions.
TEST_CASE("interval coverage of a correlated GRF on periodic walls with paper cells", "[.periodic][slow][stat]") {
  check_coverage("grf", CellEstimator::paper, true);
}
// The capped paper estimator (CellOptions::max_cells_per_wall), as H4 --scale reads big slab
// walls: a seeded subset of the centres, the same subset for the data, the truth and the interval
// model. On the periodic walls (every contact a centre, about 760 per wall) 150 cells per wall.
// Both are hidden (run by name: `test_interval_coverage "[.capped]"`), and their measured coverage
// is in README ("The interval"). Why the iid case too: alone it takes 45 s, but in CI's `ctest -j2`
// beside a GRF case, each with OpenMP threads on 2 cores, it took 620 s, and that GRF case 2193 s
// against 1311 s in the CI before (session 16); CI has 90 min.
TEST_CASE("interval coverage of iid forces on periodic walls with 150 paper cells per wall", "[.capped][slow][stat]") {
  check_coverage("iid", CellEstimator::paper, true, 150);
}
TEST_CASE("interval coverage of a correlated GRF on periodic walls with 150 paper cells per wall",
          "[.capped][slow][stat]") {
  check_coverage("grf", CellEstimator::paper, true, 150);
}

// Regression dilution gone: on iid forces with independent cells the mean s is near the CLT's -2.
// 2000 repetitions give the mean to ±0.01 (standard error measured ~0.005), so |mean + 2| <= 0.1
// fails by chance with negligible probability; a real bias of the old size (-1.81) fails it.
TEST_CASE("n(δ) exponent: mean s on iid forces with independent cells is -2 within 0.1", "[slow][stat]") {
  const auto layout = rsa_walls(kWall, kWall, 6, 20261216);
  const auto g = truth("iid");
  for (double alpha : {0.0, 0.05}) {
    const Expectation e = expectation(layout, *g, CellEstimator::independent, alpha, 13);
    std::printf("independent cells, alpha = %.2f: mean s = %.4f ± %.4f (%d repetitions)\n", alpha, e.s, e.s_se,
                kTruthReps);
    CHECK(std::abs(e.s + 2.0) <= 0.1);
  }
}

// Size of the shuffle null: iid forces are exchangeable within a wall, so the rank test at K = 99
// rejects at p < 0.05 with probability 4/100 = 4 % (p <= 0.04 needs rank 1 or 2 on either side).
// Over 300 sets the rejection count is Binomial(300, 0.04): mean 12, sd 3.4; the acceptance bound
// 7 % (21 sets) lies 2.65 sd above: a false failure with probability ≈ 0.005.
TEST_CASE("null test size: iid forces against the shuffle null", "[slow][stat]") {
  const auto layout = rsa_walls(kWall, kWall, 6, 20261216);
  const auto g = truth("iid");
  AnalysisOptions o = options(CellEstimator::paper, 0, false);
  o.nulls = {null_ensemble_factory("shuffle")};
  o.ensemble = 99;
  const int sets = 300;
  int reject_s = 0, reject_t = 0;
  for (int r = 0; r < sets; ++r) {
    const auto a = analyse_pressure_cells(draw(layout, *g, 17, static_cast<std::uint64_t>(r)), o);
    REQUIRE(a.null_tests.size() == 1);
    reject_s += a.null_tests[0].n_delta.p_value < 0.05;
    reject_t += a.null_tests[0].sigma_r.p_value < 0.05;
  }
  std::printf("shuffle null size over %d iid sets: s rejected %.3f, t rejected %.3f\n", sets,
              static_cast<double>(reject_s) / sets, static_cast<double>(reject_t) / sets);
  CHECK(reject_s <= 0.07 * sets);
  CHECK(reject_t <= 0.07 * sets);
}
