// Mirror test of src/cell_design (the sensor-design answer) and of the analyser's input hygiene.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "models/force_pdfs.h"
#include "models/iid_generators.h"
#include "models/null_ensembles.h"
#include "study_support/study_walls.h"
#include "src/cell_design.h"
#include "src/errors.h"
#include "src/field_csv.h"
#include "src/realisation_store.h"
#include "src/sample_statistics.h"

using namespace granforce;

namespace {
std::vector<WallForceField> iid_walls(double l, int count, std::uint64_t seed) {
  auto walls = rsa_walls(l, l, count, seed);
  const IidForceGenerator gen(make_force_pdf("uniform", ForcePdfOptions{}));
  for (size_t w = 0; w < walls.size(); ++w) {
    Rng rng = make_stream(seed + 1, w);
    walls[w] = gen.sample(walls[w], rng);
  }
  return walls;
}
DesignOptions options(double tolerance, double confidence) {
  DesignOptions o;
  o.tolerance = tolerance;
  o.confidence = confidence;
  o.cells.r_min = 1;
  o.cells.r_max = 8;
  o.cells.r_step = 0.5;
  o.interval_model = interval_model_factory();
  return o;
}
}  // namespace

// The CLT answer is eq. (9) exactly: n = (Φ⁻¹(1-α/2) σ_w/(<f> tolerance))², with σ_w/<f> the
// pooled force c.v. of the walls (a closed form: tolerance 1e-12 relative, rounding only).
TEST_CASE("design-cell: the CLT answer is eq. (9) of the walls' force c.v.", "[unit]") {
  const auto walls = iid_walls(40, 4, 3);
  const CellDesign d = design_cell(walls, options(0.10, 0.90));
  const double z = normal_quantile(0.95);
  CHECK(d.clt.n == Approx(std::pow(z * d.force_cv / 0.10, 2)).epsilon(1e-12));
  // Uniform forces on [0, 2]: c.v. 1/√3; 4 walls of ~700 contacts give it to ~2 % (1/√(2·2800)).
  CHECK(d.force_cv == Approx(1 / std::sqrt(3.0)).epsilon(0.06));
}

// A loose tolerance is reached on the grid: the direct answer is found, preferred, its coverage
// at that radius is >= the confidence and below it at the radius before (its definition).
TEST_CASE("design-cell: the direct answer is the first radius from which coverage stays above the confidence",
          "[unit]") {
  const auto walls = iid_walls(40, 4, 5);
  const CellDesign d = design_cell(walls, options(0.30, 0.90));
  REQUIRE(d.direct.found);
  CHECK(d.answer == "direct");
  size_t k = 0;
  while (d.radii[k].r_star < d.direct.r_star) ++k;
  for (size_t j = k; j < d.radii.size(); ++j) CHECK(d.radii[j].coverage >= 0.90);
  if (k > 0) CHECK(d.radii[k - 1].coverage < 0.90);
  CHECK(d.realisations == 200);
  CHECK(d.direct.r_star_low <= d.direct.r_star);
  CHECK(d.direct.r_star <= d.direct.r_star_high);
}

// The model check: an interval model that reproduces the walls (the default copula on iid
// forces) gives no warning; one whose forces spread ten times less than the walls' reaches the
// confidence at the smallest radius in every realisation, far below the walls' own R*, and the
// answer is flagged. The check's false alarm for a right model is about 2 % (kModelCheckP: at
// most one of 200 realisations beyond the walls' value); the seeds here are fixed, so the passing
// case is one draw of it.
namespace {
class NarrowEnsemble : public ForceEnsemble {
 public:
  explicit NarrowEnsemble(const std::vector<WallForceField>& walls) : walls_(walls) {}
  std::string name() const override { return "narrow"; }
  std::string description() const override { return "the walls' forces pulled to their mean by 0.9"; }
  std::vector<Eigen::VectorXd> draw(Rng&) const override {
    std::vector<Eigen::VectorXd> out;
    for (const auto& w : walls_) {
      const Eigen::VectorXd& f = w.forces;
      const double m = f.mean();
      out.push_back((f.array() - m) * 0.1 + m);
    }
    return out;
  }

 private:
  std::vector<WallForceField> walls_;
};
bool has_model_warning(const CellDesign& d) {
  for (const auto& w : d.warnings)
    if (w.find("does not reproduce") != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("design-cell: an interval model that does not reproduce the walls' answer is flagged", "[unit]") {
  const auto walls = iid_walls(40, 4, 5);
  const CellDesign right = design_cell(walls, options(0.30, 0.90));
  REQUIRE(right.direct.found);
  CHECK_FALSE(has_model_warning(right));
  DesignOptions o = options(0.30, 0.90);
  o.interval_model = [](const std::vector<WallForceField>& w) { return std::make_shared<NarrowEnsemble>(w); };
  const CellDesign wrong = design_cell(walls, o);
  REQUIRE(wrong.direct.found);
  CHECK(wrong.direct.r_star > o.cells.r_min);
  CHECK(has_model_warning(wrong));
}

// Two questions on one set of realisations (DesignOptions::realisations, as H9 asks them): the
// second call is served from the store, and both give exactly what a call without it gives.
TEST_CASE("design-cell: a realisation store shares the interval model's fields without changing a number", "[unit]") {
  const auto walls = iid_walls(40, 4, 5);
  const auto model = interval_model_factory()(walls);
  RealisationStore store(std::size_t(1) << 28);
  for (auto [tol, conf] : {std::pair{0.30, 0.90}, std::pair{0.20, 0.95}}) {
    DesignOptions plain = options(tol, conf);
    plain.interval_model = [model](const std::vector<WallForceField>&) { return model; };
    DesignOptions shared = plain;
    shared.realisations = &store;
    const CellDesign a = design_cell(walls, plain), b = design_cell(walls, shared);
    CHECK(a.direct.r_star == b.direct.r_star);
    CHECK(a.direct.r_star_low == b.direct.r_star_low);
    CHECK(a.direct.r_star_high == b.direct.r_star_high);
    CHECK(a.direct.n_low == b.direct.n_low);
    CHECK(a.power_law.n_high == b.power_law.n_high);
    CHECK(a.clt.n_low == b.clt.n_low);
  }
  CHECK(store.kept() == 200);
  CHECK(store.reused() == 200);
}

// A tight tolerance on small walls: no grid radius reaches it, the answer is the power law, and a
// cell that covers more than max_wall_fraction of a wall is flagged.
TEST_CASE("design-cell: an answer larger than a tenth of the wall is flagged", "[unit]") {
  const auto walls = iid_walls(24, 4, 7);
  DesignOptions o = options(0.03, 0.95);
  o.cells.r_max = 5;
  const CellDesign d = design_cell(walls, o);
  CHECK_FALSE(d.direct.found);
  CHECK(d.answer == "power_law");
  CHECK(d.power_law.wall_fraction > 0.10);
  CHECK(d.power_law.note.find("of a wall") != std::string::npos);
  REQUIRE_FALSE(d.warnings.empty());
}

TEST_CASE("design-cell and the analyser refuse interval realisations that cannot give an interval", "[unit]") {
  const auto walls = iid_walls(30, 2, 9);
  DesignOptions o = options(0.1, 0.9);
  o.bootstrap = 50;
  CHECK_THROWS_AS(design_cell(walls, o), InputError);
  AnalysisOptions a;
  a.cells.r_max = 4;
  a.bootstrap = 99;
  CHECK_THROWS_AS(analyse_pressure_cells(walls, a), InputError);
  a.bootstrap = 0;  // no interval asked: null in the JSON, never [v, v]
  const CellAnalysis r = analyse_pressure_cells(walls, a);
  CHECK_FALSE(r.n_delta.has_interval);
  CHECK(std::isnan(r.n_delta.ci_low));
  CHECK_FALSE(r.n_delta.no_interval.empty());
}

TEST_CASE("input hygiene: the same wall twice, by path or by content, and coincident contacts are refused",
          "[unit][io]") {
  const auto walls = iid_walls(20, 1, 11);
  const auto dir = std::filesystem::temp_directory_path() / "granforce-test-hygiene";
  std::filesystem::create_directories(dir);
  const std::string a = (dir / "a.csv").string(), b = (dir / "b.csv").string();
  write_field_csv(a, walls[0]);
  write_field_csv(b, walls[0]);
  CHECK_THROWS_AS(read_field_csvs({a, a}), InputError);
  CHECK_THROWS_AS(read_field_csvs({a, (dir / "." / "a.csv").string()}), InputError);
  CHECK_THROWS_AS(read_field_csvs({a, b}), InputError);
  WallForceField twice = walls[0];
  twice.positions.col(1) = twice.positions.col(0);
  AnalysisOptions o;
  o.cells.r_max = 3;
  o.bootstrap = 0;
  CHECK_THROWS_AS(analyse_pressure_cells({twice}, o), InputError);
  std::filesystem::remove_all(dir);
}
