// Mirror test of src/cell_layout (the cell sweep that replaced the stored neighbour lists) and of
// the periodic walls' cells and C(r):
//  - regression: the N = 8000 cube's six walls (tests/data/cube8000, the main job's packing
//    dem-N8000-nu0.680-lsd-fire-s1 at engine key 3) give the numbers the sorted-neighbour-list
//    analyser of commit cd99ebc gave (`granforce analyze tests/data/cube8000/wall-*.csv --r-min 1
//    --r-max 6 --r-step 0.25 --alpha 0 --cells paper|independent --seed 1 --null
//    shuffle,fixed-sum,iid,grf`, and `design-cell ... --tolerance 0.05 --confidence 0.95 --r-max
//    6`, the main job's commands). Counts and rank p-values are exact; sums of forces over a cell and
//    over cells now run in another order (rings, chunks of the grid order), which moves the last
//    bits: measured 2e-13 relative at most (σ_P, which takes a difference of two sums), so the
//    tolerance is 1e-10 relative.
//  - the sweep's statistics equal those of every centre's pressures (CellSamples), and do not
//    depend on the thread count;
//  - periodic walls: minimum-image counts equal the naive scan's, every contact is a centre, R*_max
//    up to half the period, and a rigid shift of every contact (mod the period) changes no cell
//    count and no C(r) pair count.
#include <omp.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <string>

#include "models/null_ensembles.h"
#include "tests/poisson_wall.h"
#include "src/cell_design.h"
#include "src/cell_statistics.h"
#include "src/correlation.h"
#include "src/errors.h"
#include "src/field_csv.h"
#include "src/rng.h"

using namespace granforce;

namespace {

std::vector<WallForceField> cube_walls() {
  std::vector<std::string> files;
  for (const char* w : {"x0", "x1", "y0", "y1", "z0", "z1"})
    files.push_back(std::string(GRANFORCE_TEST_DATA) + "/cube8000/wall-" + w + ".csv");
  return read_field_csvs(files);
}

void check_close(double got, double want, const char* what) {
  INFO(what << ": got " << got << ", cd99ebc gave " << want);
  CHECK(std::abs(got - want) <= 1e-10 * std::abs(want));
}

struct Recorded {
  double s, s_low, s_high, t, t_low, t_high;
  struct Null {
    const char* model;
    double s_p, s_mean, t_p, t_mean;
  } nulls[4];
  struct Radius {
    double r_star, mean_n, mu_p, sigma_p, delta_alpha;
  } first, last;
  long centres, used;
};

// From `granforce analyze` of cd99ebc on tests/data/cube8000 (summary.json, full precision),
// except the intervals and the grf null's numbers, which draw from the copula fitted to each wall's
// C(r) (models/grf_match.h). Those are of session 16's commit, which starts the fit's wavelengths
// at the bins' Nyquist wavelength: walls x1 and z1 had taken λ = 0.5 r_max, an aliased fit. It
// moved the grf null's s p-value from 0.20 to 0.38 (paper cells) and from 0.14 to 0.16
// (independent), and its t p-value from 0.28 to 0.36 (independent). (An earlier change, the
// fitted length bounded by the measured range, had moved the paper cells' from 0.22 to 0.20.)
// Every number that does not draw from the copula is cd99ebc's.
const Recorded kPaper = {-1.62115530339324,
                         -1.9625693207397858,
                         -1.345729718086831,
                         -1.2969541996850695,
                         -1.4629633526961447,
                         -1.1503425229295872,
                         {{"shuffle", 0.34, -1.8191670424641073, 0.04, -1.0535701744364117},
                          {"fixed-sum", 0.36, -1.778747855261099, 0.02, -1.071226106812796},
                          {"iid", 0.12, -1.833694303618083, 0.02, -1.0306857317695026},
                          {"grf", 0.38, -1.7920898962989964, 0.02, -1.0652112817058639}},
                         {1.0, 1.0028530670470757, 1248.2594836822734, 783.3342781454213, 2141.132698291},
                         {6.0, 48.400855920114125, 1696.2890991637278, 103.48905667278184, 331.51739838448555},
                         701,
                         701};
const Recorded kIndependent = {-1.4099362976341419,
                               -2.395411978686085,
                               -1.0136199222654698,
                               -1.1985773372560367,
                               -1.6640264029715333,
                               -0.7172264508914116,
                               {{"shuffle", 0.18, -2.206320548702748, 0.3, -0.9603839756751555},
                                {"fixed-sum", 0.16, -2.105039393622866, 0.48, -1.0182443309860696},
                                {"iid", 0.1, -2.2440999932555603, 0.22, -0.9581449802006841},
                                {"grf", 0.16, -2.1358396560437467, 0.36, -0.9942994232199237}},
                               {1.0, 1.0, 942.2759877845949, 581.0520488449821, 1044.6845113612287},
                               {6.0, 47.84615384615385, 1694.4001415708976, 103.13522478124601, 185.51809238416809},
                               701,
                               13};

void check_analysis(const CellAnalysis& a, const Recorded& r) {
  CHECK(a.centres == r.centres);
  CHECK(a.cells_used == r.used);
  check_close(a.n_delta.value, r.s, "s");
  check_close(a.n_delta.ci_low, r.s_low, "s ci_low");
  check_close(a.n_delta.ci_high, r.s_high, "s ci_high");
  check_close(a.sigma_r.value, r.t, "t");
  check_close(a.sigma_r.ci_low, r.t_low, "t ci_low");
  check_close(a.sigma_r.ci_high, r.t_high, "t ci_high");
  REQUIRE(a.null_tests.size() == 4);
  for (int i = 0; i < 4; ++i) {
    INFO("null " << r.nulls[i].model);
    CHECK(a.null_tests[static_cast<size_t>(i)].model == r.nulls[i].model);
    CHECK(a.null_tests[static_cast<size_t>(i)].n_delta.p_value == r.nulls[i].s_p);  // ranks: exact
    CHECK(a.null_tests[static_cast<size_t>(i)].sigma_r.p_value == r.nulls[i].t_p);
    check_close(a.null_tests[static_cast<size_t>(i)].n_delta.mean, r.nulls[i].s_mean, "null mean s");
    check_close(a.null_tests[static_cast<size_t>(i)].sigma_r.mean, r.nulls[i].t_mean, "null mean t");
  }
  for (const auto* x : {&r.first, &r.last}) {
    const auto& got = x == &r.first ? a.radii.front() : a.radii.back();
    CHECK(got.r_star == x->r_star);
    CHECK(got.mean_n == x->mean_n);  // integer sums: exact
    check_close(got.mu_p, x->mu_p, "mu_P");
    check_close(got.sigma_p, x->sigma_p, "sigma_P");
    check_close(got.delta_alpha, x->delta_alpha, "delta_alpha");
  }
}

AnalysisOptions main_job_options(CellEstimator cells) {
  AnalysisOptions opt;
  opt.cells.r_min = 1;
  opt.cells.r_max = 6;
  opt.cells.r_step = 0.25;
  opt.cells.cells = cells;
  opt.seed = 1;
  opt.interval_model = interval_model_factory();
  opt.nulls = parse_null_list("shuffle,fixed-sum,iid,grf");
  return opt;
}

}  // namespace

TEST_CASE("N = 8000 cube: the cell sweep gives cd99ebc's exponents, cells and copula-free nulls, and the recorded intervals",
          "[regression][cells]") {
  const auto walls = cube_walls();
  SECTION("paper cells") {
    check_analysis(analyse_pressure_cells(walls, main_job_options(CellEstimator::paper)), kPaper);
  }
  SECTION("independent cells") {
    check_analysis(analyse_pressure_cells(walls, main_job_options(CellEstimator::independent)), kIndependent);
  }
  SECTION("design-cell at +-5 % / 95 %") {
    DesignOptions o;
    o.tolerance = 0.05;
    o.confidence = 0.95;
    o.cells.r_min = 1;
    o.cells.r_max = 6;
    o.cells.r_step = 0.25;
    o.seed = 1;
    o.interval_model = interval_model_factory();
    const CellDesign d = design_cell(walls, o);
    CHECK_FALSE(d.direct.found);
    CHECK(d.answer == "power_law");
    check_close(d.power_law.n, 198.08566660214038, "power-law n");
    check_close(d.power_law.n_low, 88.40342259166775, "power-law n_low");
    check_close(d.power_law.n_high, 347.9411801064673, "power-law n_high");
    check_close(d.power_law.r_star, 12.138115205301652, "power-law R*");
    check_close(d.exponent, -1.5531593851352148, "s at alpha = 0.05");
    check_close(d.clt.n, 687.2796365362976, "CLT n");
    check_close(d.clt.n_low, 647.8448456006344, "CLT n_low");
  }
}

TEST_CASE("the sweep's per-radius statistics equal those of every centre's pressures, for any thread count",
          "[unit][cells]") {
  const std::vector<WallForceField> walls = {granforce::testing::poisson_wall(40, 700, 21, false),
                                             granforce::testing::poisson_wall(36, 560, 22, true)};
  for (CellEstimator e : {CellEstimator::paper, CellEstimator::independent}) {
    CellOptions opt;
    opt.r_min = 0.5;
    opt.r_max = 6;
    opt.r_step = 0.5;
    opt.cells = e;
    const CellLayout layout = make_cell_layout(walls, opt);
    const auto samples = sample_pressure_cells(walls, opt);
    for (double alpha : {0.0, 0.1}) {
      const auto a = radius_statistics(layout, walls, alpha, 1.0, 0.5, true, 0.05);
      const auto b = radius_statistics(samples, samples.used, alpha, 1.0, 0.5, true, 0.05);
      REQUIRE(a.size() == b.size());
      for (size_t k = 0; k < a.size(); ++k) {
        INFO("R* = " << a[k].r_star << ", alpha = " << alpha);
        CHECK(a[k].cells == b[k].cells);
        CHECK(a[k].mean_n == b[k].mean_n);
        CHECK(a[k].var_n == b[k].var_n);
        CHECK(a[k].mu_p == Approx(b[k].mu_p).epsilon(1e-13));
        CHECK(a[k].sigma_p == Approx(b[k].sigma_p).epsilon(1e-11));
        CHECK(a[k].delta_alpha == Approx(b[k].delta_alpha).epsilon(1e-12));
        CHECK(a[k].coverage == b[k].coverage);
      }
    }
    // Chunks of the grid order, not threads, fix the order of every sum: the same bytes.
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto one = radius_statistics(layout, walls, 0.0, 1.0, 0.5);
    omp_set_num_threads(2);
    const auto two = radius_statistics(layout, walls, 0.0, 1.0, 0.5);
    omp_set_num_threads(threads);
    for (size_t k = 0; k < one.size(); ++k) {
      CHECK(one[k].mu_p == two[k].mu_p);
      CHECK(one[k].sigma_p == two[k].sigma_p);
      CHECK(one[k].delta_alpha == two[k].delta_alpha);
    }
  }
}

// CellOptions::max_cells_per_wall: the paper estimator reads a seeded subset of each wall's
// centres, exactly the cap where a wall has more, every centre where it has fewer; the sweep's
// statistics are those of that subset's pressures; each wall draws on its own stream; and the
// independent estimator ignores the cap. Exact checks (counts, indices); the subset's statistics
// against CellSamples at the tolerances of the case above.
TEST_CASE("paper cells capped per wall: a seeded subset of each wall's centres", "[unit][cells]") {
  const auto w0 = granforce::testing::poisson_wall(40, 700, 21, false);
  const auto w1 = granforce::testing::poisson_wall(36, 560, 22, true);
  CellOptions opt;
  opt.r_min = 0.5;
  opt.r_max = 6;
  opt.r_step = 0.5;
  const CellLayout all = make_cell_layout({w0, w1}, opt);
  long eligible[2] = {0, 0};
  for (int w : all.wall) ++eligible[w];
  REQUIRE(eligible[0] > 120);  // the edged wall: contacts >= 6 r_max from every edge
  REQUIRE(eligible[1] == 560);  // the periodic wall: every contact
  opt.max_cells_per_wall = 120;
  const CellLayout capped = make_cell_layout({w0, w1}, opt);
  long per_wall[2] = {0, 0};
  for (int c : capped.used) ++per_wall[capped.wall[static_cast<size_t>(c)]];
  CHECK(per_wall[0] == 120);
  CHECK(per_wall[1] == 120);
  CHECK(std::is_sorted(capped.used.begin(), capped.used.end()));
  CHECK(std::adjacent_find(capped.used.begin(), capped.used.end()) == capped.used.end());
  CHECK(capped.centres() == all.centres());
  // The same seed gives the same cells; another seed others.
  CHECK(make_cell_layout({w0, w1}, opt).used == capped.used);
  CellOptions other = opt;
  other.seed = 2;
  CHECK(make_cell_layout({w0, w1}, other).used != capped.used);
  // Wall 1's subset does not depend on wall 0's centres (its own stream).
  const auto w0b = granforce::testing::poisson_wall(40, 650, 23, false);
  const CellLayout b = make_cell_layout({w0b, w1}, opt);
  std::vector<int> c1a, c1b;
  for (int c : capped.used)
    if (capped.wall[static_cast<size_t>(c)] == 1) c1a.push_back(capped.contact[static_cast<size_t>(c)]);
  for (int c : b.used)
    if (b.wall[static_cast<size_t>(c)] == 1) c1b.push_back(b.contact[static_cast<size_t>(c)]);
  CHECK(c1a == c1b);
  // The sweep's statistics are those of the subset's pressures.
  const auto samples = sample_pressure_cells({w0, w1}, CellOptions{opt.r_min, opt.r_max, opt.r_step});
  const std::vector<std::vector<int>> rows(samples.r_star.size(), capped.used);
  const auto a = radius_statistics(capped, {w0, w1}, 0.0, 1.0, 0.5, true, 0.05);
  const auto ref = radius_statistics(samples, rows, 0.0, 1.0, 0.5, true, 0.05);
  REQUIRE(a.size() == ref.size());
  for (size_t k = 0; k < a.size(); ++k) {
    INFO("R* = " << a[k].r_star);
    CHECK(a[k].cells == 240);
    CHECK(a[k].mean_n == ref[k].mean_n);
    CHECK(a[k].mu_p == Approx(ref[k].mu_p).epsilon(1e-13));
    CHECK(a[k].sigma_p == Approx(ref[k].sigma_p).epsilon(1e-11));
    CHECK(a[k].delta_alpha == Approx(ref[k].delta_alpha).epsilon(1e-12));
  }
  // A cap no wall reaches leaves every centre; the independent estimator ignores the cap.
  opt.max_cells_per_wall = 560;
  CHECK(make_cell_layout({w0, w1}, opt).used == all.used);
  opt.max_cells_per_wall = 120;
  opt.cells = CellEstimator::independent;
  CellOptions uncapped = opt;
  uncapped.max_cells_per_wall = 0;
  CHECK(make_cell_layout({w0, w1}, opt).used == make_cell_layout({w0, w1}, uncapped).used);
  opt.max_cells_per_wall = -1;
  CHECK_THROWS_WITH(make_cell_layout({w0, w1}, opt), Catch::Contains("--max-cells-per-wall"));
}

TEST_CASE("periodic wall: every contact a centre, minimum-image cells as the naive scan, R*_max up to half the period",
          "[unit][cells]") {
  const WallForceField w = granforce::testing::poisson_wall(30, 400, 31, true);
  CellOptions opt;
  opt.r_min = 1;
  opt.r_max = 15;  // exactly half the period: allowed
  opt.r_step = 1;
  const auto fast = sample_pressure_cells({w}, opt);
  const auto slow = sample_pressure_cells_naive({w}, opt);
  CHECK(fast.pressure.rows() == 400);
  CHECK((fast.count.array() == slow.count.array()).all());
  CHECK(((fast.pressure - slow.pressure).array().abs() <= 1e-12 * slow.pressure.array().abs().max(1e-300)).all());
  opt.r_max = 15.5;
  CHECK_THROWS_WITH(sample_pressure_cells({w}, opt), Catch::Contains("exceeds half the period"));
}

TEST_CASE("periodic wall: a rigid shift of every contact changes no cell count and no C(r) pair count",
          "[unit][cells][corr]") {
  const WallForceField w = granforce::testing::poisson_wall(32, 450, 41, true);
  WallForceField shifted = w;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    shifted.positions(0, i) = std::fmod(w.positions(0, i) + 11.3, 32.0);
    shifted.positions(1, i) = std::fmod(w.positions(1, i) + 20.7, 32.0);
  }
  CellOptions opt;
  opt.r_min = 1;
  opt.r_max = 12;
  opt.r_step = 0.5;
  const auto a = sample_pressure_cells({w}, opt), b = sample_pressure_cells({shifted}, opt);
  CHECK((a.count.array() == b.count.array()).all());
  CorrelationOptions co;
  co.corr_bin = 0.5;
  co.corr_max = 16;  // half the period
  const auto ca = correlation_function({w}, co), cb = correlation_function({shifted}, co);
  REQUIRE(ca.size() == cb.size());
  long pairs = 0;
  for (size_t k = 0; k < ca.size(); ++k) {
    CHECK(ca[k].pairs == cb[k].pairs);
    CHECK(ca[k].c == Approx(cb[k].c).epsilon(1e-12));
    pairs += ca[k].pairs;
  }
  // Every contact is a centre: the pairs within half the period are counted from both ends.
  long expected = 0;
  for (Eigen::Index i = 0; i < w.size(); ++i)
    for (Eigen::Index j = 0; j < w.size(); ++j) {
      if (i == j) continue;
      double dx = w.positions(0, i) - w.positions(0, j), dy = w.positions(1, i) - w.positions(1, j);
      dx -= 32 * std::round(dx / 32);
      dy -= 32 * std::round(dy / 32);
      expected += std::sqrt(dx * dx + dy * dy) < 16;
    }
  CHECK(pairs == expected);
  co.corr_max = 16.5;
  CHECK_THROWS_WITH(correlation_function({w}, co), Catch::Contains("exceeds half the period"));
}
