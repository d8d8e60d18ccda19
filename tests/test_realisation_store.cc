// src/realisation_store.h and its use in src/exponent_scan.h: a kept realisation is the one a
// fresh draw gives, the budget bounds what is kept without changing what is returned, and a scan
// that shares its models and realisations across rows gives every row the numbers of a row
// analysed on its own. These are identities (same streams, same arithmetic), so the comparisons
// are exact: no tolerance, and no false-failure rate to state.
#include <catch2/catch.hpp>

#include <memory>

#include "models/null_ensembles.h"
#include "models/rsa_layout.h"
#include "src/cell_statistics.h"
#include "src/exponent_scan.h"
#include "src/realisation_store.h"
#include "tests/correlated_grf.h"

using namespace granforce;

namespace {

// Two 40 x 40 walls of RSA contacts with correlated forces (exponential C(r), ℓ = 2 r_max,
// q-model marginal), so the interval model fits a GRF and draws through it.
std::vector<WallForceField> walls() {
  const auto g = testing::correlated_qmodel_grf(2.0);
  RsaOptions ro;
  ro.lx = ro.ly = 40;
  std::vector<WallForceField> out;
  for (std::uint64_t w = 0; w < 2; ++w) {
    Rng layout_rng = make_stream(7, w);
    Rng force_rng = make_stream(8, w);
    out.push_back(g->sample(rsa_layout(ro, layout_rng), force_rng));
  }
  return out;
}

bool same(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].size() != b[i].size() || a[i] != b[i]) return false;
  return true;
}

bool same(const ExponentEstimate& a, const ExponentEstimate& b) {
  return a.value == b.value && a.ci_low == b.ci_low && a.ci_high == b.ci_high && a.model_stderr == b.model_stderr;
}

}  // namespace

TEST_CASE("a kept realisation is the one a fresh draw from the same stream gives", "[store]") {
  const auto w = walls();
  const auto model = interval_model_factory()(w);
  RealisationStore store(std::size_t{1} << 26);
  Rng rng = make_stream(3, 41);
  const auto fresh = model->draw(rng);
  const auto first = store.draw(*model, 3, 41);
  const auto again = store.draw(*model, 3, 41);
  CHECK(same(fresh, first));
  CHECK(same(fresh, again));
  CHECK(store.kept() == 1);
  CHECK(store.reused() == 1);
  CHECK(store.bytes() == static_cast<std::size_t>(w[0].size() + w[1].size()) * sizeof(double));
  // Another stream, seed or model is another realisation.
  CHECK_FALSE(same(first, store.draw(*model, 3, 42)));
  CHECK_FALSE(same(first, store.draw(*model, 4, 41)));
  const auto shuffle = null_ensemble_factory("shuffle")(w);
  CHECK_FALSE(same(first, store.draw(*shuffle, 3, 41)));
  CHECK(store.kept() == 4);
}

TEST_CASE("past its budget the store keeps nothing more and returns the same fields", "[store]") {
  const auto w = walls();
  const auto model = interval_model_factory()(w);
  RealisationStore store(0);
  Rng rng = make_stream(3, 5);
  CHECK(same(model->draw(rng), store.draw(*model, 3, 5)));
  CHECK(same(store.draw(*model, 3, 5), store.draw(*model, 3, 5)));
  CHECK(store.kept() == 0);
  CHECK(store.bytes() == 0);
  CHECK(store.reused() == 0);
  CHECK(store.redrawn() == 3);
}

TEST_CASE("a scan sharing models and realisations gives each row the numbers of a row analysed alone",
          "[store][scan]") {
  const auto w = walls();
  AnalysisOptions base;
  base.cells.r_min = 1;
  base.cells.r_step = 0.25;
  base.bootstrap = 100;
  base.interval_model = interval_model_factory();
  base.nulls = parse_null_list("shuffle,grf");
  base.ensemble = 19;
  base.seed = 11;
  const std::vector<double> radii = {2.5, 4};
  const std::vector<CellEstimator> estimators = {CellEstimator::paper, CellEstimator::independent};
  RealisationStore store(std::size_t{1} << 28);
  AnalysisOptions with_store = base;
  with_store.realisations = &store;
  const auto rows = exponent_scan(w, "test", radii, estimators, with_store);
  REQUIRE(rows.size() == 4);
  // Every row after the first reads all its realisations from the store.
  CHECK(store.kept() == base.bootstrap + 2 * base.ensemble);
  CHECK(store.reused() == 3 * (base.bootstrap + 2 * base.ensemble));
  size_t i = 0;
  for (double r : radii)
    for (CellEstimator est : estimators) {
      AnalysisOptions alone = base;
      alone.cells.r_max = r;
      alone.cells.cells = est;
      const auto a = analyse_pressure_cells(w, alone);
      const auto& s = rows[i++];
      INFO("R*_max = " << r << ", " << to_string(est));
      REQUIRE(s.error.empty());
      CHECK(same(s.analysis.n_delta, a.n_delta));
      CHECK(same(s.analysis.sigma_r, a.sigma_r));
      REQUIRE(s.analysis.null_tests.size() == 2);
      for (size_t k = 0; k < 2; ++k) {
        CHECK(s.analysis.null_tests[k].n_delta.p_value == a.null_tests[k].n_delta.p_value);
        CHECK(s.analysis.null_tests[k].sigma_r.mean == a.null_tests[k].sigma_r.mean);
      }
      CHECK(s.analysis.interval_method == a.interval_method);
    }
}
