// H4 finite size: is the n ∝ δ^-1.5 anomaly a finite-wall effect (the paper's open question)?
//
// Provenance: DEM packings (dem::make_packing: ν = 0.68, linear spring-dashpot, growth, FIRE to
// Ekin/Epot <= 1e-7, seed --seed) at N = 2000, 8000 and 20000 in cubes (default), or with --scale
// periodic slabs L x L x 12 r_max (`granforce dem --box L,L,12 --periodic xy`) at N = 8000 …
// 10⁶, every one relaxed by L-BFGS and read by at most 1000 paper cells per wall (the options
// --slab-thickness, --max-cells-per-wall and --relax override either), or the packings given by --from
// DIR... (directories with wall-*.csv and summary.json, e.g. from `granforce dem` or `granforce import lammps`). Packings are cached in CACHE/dem-*/
// (--cache, default packings/ beside OUT) and reused when their options match. On each packing's six walls the
// exponents s (<n> ∝ (δ_0/μ_P)^s) and t (σ_P/μ_P ∝ R*^t) are measured, with calibrated 95 %
// intervals (src/cell_statistics.h), at R_max/L in {0.10, 0.15, 0.20, 0.25, 0.30} and at the fixed
// R*_max = 3, with both estimators; an ensemble of shuffles of the same walls (--ensemble, one
// field per wall each) is the null that shares every geometric effect but no correlation.
// Verdicts: at the largest N, does the DEM's s or t differ from its shuffle null (rank p < 0.05)?
// Does the shuffle null itself bend s from -2 (the estimator's finite-wall effect)? Does s move
// towards -2 from the smallest to the largest N at fixed R_max/L (intervals apart)?
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "models/null_ensembles.h"
#include "src/text.h"
#include "src/errors.h"
#include "src/exponent_scan.h"
#include "src/study_report.h"
#include "study_support/study_packings.h"
#include "study_support/study_program.h"

using namespace granforce;

namespace {

const ExponentScanRow* find(const std::vector<ExponentScanRow>& rows, const std::string& label, const std::string& est,
                            double frac) {
  const ExponentScanRow* best = nullptr;
  for (const auto& r : rows)
    if (r.label == label && r.estimator == est && r.error.empty() &&
        (!best || std::abs(r.r_max_over_l() - frac) < std::abs(best->r_max_over_l() - frac)))
      best = &r;
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  studies::StudyProgram study("h4_finite_size",
                              "H4: the exponents against R_max/L and against N (is the anomaly a finite-size effect?)");
  std::string cache;
  int bootstrap = 200, ensemble = 99;
  bool scale = false;
  std::string relax;
  std::vector<long> sizes;
  double slab_thickness = -1;     // -1: the default of the run (cubes; 12 with --scale)
  long max_cells_per_wall = -1;   // -1: the default of the run (every centre; 1000 with --scale)
  std::vector<std::string> from;
  CLI::App& app = study.app;
  app.add_option("--cache", cache, "where packings are cached (default: packings/ beside --out)");
  study.seed_option("DEM, shuffle and bootstrap seed");
  study.threads_option(2, 1, "DEM threads");
  app.add_option("--sizes", sizes, "particle numbers (default 2000 8000 20000; with --scale 8000 20000 100000 1000000)");
  app.add_option("--relax", relax, "DEM relaxation at every N: fire (default) or lbfgs (default with --scale)")
      ->check(CLI::IsMember({"fire", "lbfgs"}));
  app.add_option("--slab-thickness", slab_thickness,
                 "make each N a periodic slab L x L x T r_max (L from N and ν) instead of a cube; 0: cubes "
                 "(default 0; 12 with --scale)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-cells-per-wall", max_cells_per_wall,
                 "paper cells: at most this many per wall, a seeded subset of its centres (0: all; default 0, "
                 "1000 with --scale)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--from", from, "packing directories (wall-*.csv, summary.json) instead of DEM runs")
      ->check(CLI::ExistingDirectory);
  app.add_option("--bootstrap", bootstrap, "interval-model realisations of the exponent intervals (>= 100)")
      ->capture_default_str();
  app.add_option("--ensemble", ensemble, "realisations of the shuffle null per row")->capture_default_str();
  // Why --scale switches to L-BFGS: FIRE's steps to static grow as N^0.6 (47 300 at N = 10⁵), so a
  // 10⁶ cube would take hours; L-BFGS takes 13 543 at 10⁵ (dem/NOTES.md, session 9). One relaxation
  // for every N of a run: the two routes give slightly different packings (lower Epot and z), and
  // a size series must not mix them.
  // Why --scale makes slabs: a 10⁶ cube's walls are 140 r_max wide, a 10⁶ slab's 490, and the
  // slab's steps to static grow as N^0.29 against the cube's N^0.48 (dem/NOTES.md, sessions 14
  // and 15: the 10⁶ cube took 82 min to make, the slab 30). Its walls have no edges, so every
  // contact is a centre and R_max/L reaches 0.5.
  // Why at most 1000 cells per wall with --scale: the paper sweep costs cells x <n(R_max)>, so at
  // a fixed R_max/L it grows as (contacts per wall)²: the 10⁵ slab's two walls (10⁴ contacts each)
  // took 109 s with every centre, and that scaling puts the 10⁶ slab's at about 3 h. The 8000
  // slab has about 830 contacts per wall, so 1000 keeps every size near the same number of cells,
  // which the α = 0 half range depends on. Our reasoning, not measured: cells at R_max/L >= 0.1
  // share most of their contacts, so a subset loses little. The coverage of its intervals is
  // measured (tests/test_interval_coverage.cc).
  study.scale_flag(scale, "bigger run: periodic slabs of thickness 12 r_max, N = 8000 to 10^6, relaxed by L-BFGS, at "
                    "most 1000 paper cells per wall (the 10^6 slab's packing alone took 30 min on 2 cores)");
  return study.run(argc, argv, [&](studies::StudyOutput& out) {
    const std::uint64_t seed = study.seed;
    const int threads = study.threads;
    if (cache.empty()) cache = studies::default_cache(study.out);
    out.keep_outside("--cache", cache);
    for (const auto& d : from) out.keep_outside("--from", d);
    if (sizes.empty())
      sizes = scale ? std::vector<long>{8000, 20000, 100000, 1000000} : std::vector<long>{2000, 8000, 20000};
    if (relax.empty()) relax = scale ? "lbfgs" : "fire";
    if (slab_thickness < 0) slab_thickness = scale ? 12.0 : 0.0;
    if (max_cells_per_wall < 0) max_cells_per_wall = scale ? 1000 : 0;
    // Every size's scene, checked before any work starts (a slab's side must reach 7 r_max).
    std::vector<dem::DemOptions> scenes;
    if (from.empty())
      for (long n : sizes) {
        dem::DemOptions o;
        o.particles = n;
        o.volume_fraction = 0.68;
        o.seed = seed;
        o.threads = threads;
        o.relax = relax;
        if (slab_thickness > 0) dem::set_slab_scene(o, n, slab_thickness);
        try {
          o = dem::plan_run(o).opt;
        } catch (const InputError& e) {
          throw InputError("--sizes " + std::to_string(n) + ": " + e.what());
        }
        scenes.push_back(o);
      }
    StudyReport report("h4_finite_size", "H4: finite size",
                       "The anomaly (s > -2, t < -1) is a finite-wall effect: it shrinks as N grows at fixed R_max/L "
                       "and appears for shuffled forces on the same walls too.");
    struct Source {
      std::string label;
      long n;
      std::vector<WallForceField> walls;
      std::string dir;
    };
    std::vector<Source> packings;
    if (!from.empty()) {
      for (const auto& d : from) {
        auto p = studies::load_packing_dir(d);
        long n = 0;
        if (p.dem_summary.contains("particles")) n = p.dem_summary["particles"].get<long>();
        packings.push_back(
            {"N=" + std::to_string(n) + " " + std::filesystem::path(d).filename().string(), n, p.walls, d});
      }
    } else {
      for (const auto& o : scenes) {
        auto p = studies::study_packing(cache, o);
        packings.push_back({"N=" + std::to_string(o.particles), o.particles, p.walls, p.dir});
      }
    }
    std::sort(packings.begin(), packings.end(), [](const Source& a, const Source& b) { return a.n < b.n; });
    AnalysisOptions a;
    a.bootstrap = bootstrap;
    a.seed = seed;
    a.cells.max_cells_per_wall = max_cells_per_wall;
    a.interval_model = interval_model_factory();
    a.nulls = parse_null_list("shuffle");
    a.ensemble = ensemble;
    const std::vector<double> fractions = {0.10, 0.15, 0.20, 0.25, 0.30};
    std::vector<ExponentScanRow> rows;
    Json jp = Json::array();
    for (const auto& p : packings) {
      const double length = mean_wall_length(p.walls);
      std::vector<double> r_list = {3.0};
      for (double f : fractions) {
        const double r = std::round(4 * f * length) / 4;  // on the 0.25 grid
        if (r >= 2 && r != 3.0) r_list.push_back(r);
      }
      std::sort(r_list.begin(), r_list.end());
      // The shuffle null is an ensemble on the same walls inside each row (AnalysisOptions::nulls).
      auto r = exponent_scan(p.walls, "DEM " + p.label, r_list, {CellEstimator::paper, CellEstimator::independent}, a);
      rows.insert(rows.end(), r.begin(), r.end());
      jp.push_back({{"label", p.label}, {"particles", p.n}, {"dir", p.dir}, {"wall_length_rmax", length}});
    }
    report.parameters() = {{"seed", seed}, {"threads", threads},      {"bootstrap", bootstrap},   {"sizes", sizes},
                           {"ensemble", ensemble}, {"from", from}, {"relax", from.empty() ? relax : std::string()},
                           {"slab_thickness", from.empty() ? slab_thickness : 0.0},
                           {"max_cells_per_wall", max_cells_per_wall},
                           {"volume_fraction", 0.68}, {"r_max_over_l", fractions}};
    report.results()["packings"] = jp;
    out.text("exponents.csv", exponent_scan_csv(rows));
    out.text("radii.csv", radius_scan_csv(rows));
    // Figures: s and t against R_max/L, one curve per (source, N), paper estimator; blocks per label.
    std::string blocks, ps = "set datafile separator ','\nset xlabel 'R_{max} / L'\nset key outside right\n";
    std::string plot_s = ps + "set ylabel 's  (<n> ∝ δ_0^s)'\nplot -2 with lines dt 2 lc 'black' title 'CLT'";
    std::string plot_t = ps + "set ylabel 't  (σ_P/μ_P ∝ R^t)'\nplot -1 with lines dt 2 lc 'black' title 'CLT'";
    int idx = 0;
    for (const auto& p : packings)
      for (const auto& lbl : {std::string("DEM")}) {
        std::vector<ExponentScanRow> sel;
        for (const auto& r : rows)
          if (r.label == lbl + " " + p.label && r.estimator == "paper" && r.error.empty()) sel.push_back(r);
        blocks += exponent_scan_csv(sel, false) + "\n\n";
        const std::string i = std::to_string(idx++), t = lbl + " " + p.label;
        plot_s += ", 'fig_blocks.csv' index " + i + " using 5:8:9:10 with yerrorlines title '" + t + "'";
        plot_t += ", 'fig_blocks.csv' index " + i + " using 5:11:12:13 with yerrorlines title '" + t + "'";
      }
    out.text("fig_blocks.csv", blocks);
    out.figure("s_vs_rmax_over_l", plot_s + "\n", 900, 500);
    out.figure("t_vs_rmax_over_l", plot_t + "\n", 900, 500);
    report.figure("s_vs_rmax_over_l.png",
                  "n(δ) exponent s against R_max/L per N (paper estimator, calibrated 95 % CIs)");
    report.figure("t_vs_rmax_over_l.png", "σ exponent t against R_max/L per N (paper estimator, 95 % CIs)");
    std::string scene = slab_thickness > 0 && from.empty()
                            ? "Periodic slabs L × L × " + display(slab_thickness, 4) + " r_max (walls at z only, no edges: "
                                  "every contact a centre)"
                            : std::string(from.empty() ? "Cubes with six walls" : "The packings given by --from");
    scene += max_cells_per_wall > 0
                 ? "; paper cells: at most " + std::to_string(max_cells_per_wall) +
                       " per wall, a seeded uniform subset of its centres (the `cells` column counts them), the "
                       "same subset for the DEM, its shuffles and the interval model."
                 : "; paper cells: every centre.";
    report.paragraph(scene);
    report.table(exponent_scan_markdown(rows));

    // Verdicts.
    // The verdicts' largest N is the largest whose rows did not all fail; one that did is named.
    auto any_row = [&](const Source& p) {
      return std::any_of(rows.begin(), rows.end(),
                         [&](const ExponentScanRow& r) { return r.label == "DEM " + p.label && r.error.empty(); });
    };
    std::size_t big_at = packings.size() - 1;
    while (big_at > 0 && !any_row(packings[big_at])) {
      report.paragraph("**Every row of DEM " + packings[big_at].label +
                       " failed** (the table says why); the verdicts below take the largest N that has results.");
      --big_at;
    }
    const auto& big = packings[big_at];
    const auto& small = packings.front();
    auto null_text = [](const ExponentScanRow& r) {
      const NullTest* t = find_null_test(r.analysis, "shuffle");
      return "s = " + format_estimate(r.analysis.n_delta) + ", shuffle " + format_null_p(r.analysis, "shuffle", true) +
             "; t = " + format_estimate(r.analysis.sigma_r) + ", shuffle " +
             format_null_p(r.analysis, "shuffle", false) +
             (t ? "; " + std::to_string(t->realisations) + " realisations of " + std::to_string(r.analysis.walls) +
                      " fields; a cell at R*_max holds " +
                      std::to_string(100 * r.analysis.covered_fraction).substr(0, 4) + " % of a wall"
                : std::string());
    };
    for (const std::string est : {"paper", "independent"}) {
      for (double f : {0.0, 0.25}) {
        const auto* r = find(rows, "DEM " + big.label, est, f);
        const NullTest* t = r ? find_null_test(r->analysis, "shuffle") : nullptr;
        if (!r || !t) continue;
        const std::string where = est + " estimator, largest N (" + big.label +
                                  "), R_max/L = " + std::to_string(r->r_max_over_l()).substr(0, 5);
        report.verdict(where + ": does the DEM's s differ from its shuffle null on the same walls (rank p < 0.05)?",
                       t->n_delta.p_value < 0.05, null_text(*r));
        report.verdict(where + ": does the DEM's t differ from its shuffle null on the same walls (rank p < 0.05)?",
                       t->sigma_r.p_value < 0.05, null_text(*r));
        // The estimator's own finite-wall bend: the shuffle null's mean against the CLT, in null sd.
        const double z = (t->n_delta.mean + 2) / t->n_delta.sd;
        report.verdict(where + ": does the shuffle null itself bend s away from the CLT's -2 (|mean + 2| > 2 sd)?",
                       std::abs(z) > 2,
                       "shuffle null s = " + std::to_string(t->n_delta.mean).substr(0, 6) + " ± " +
                           std::to_string(t->n_delta.sd).substr(0, 5) + " (" + std::to_string(z).substr(0, 5) + " sd)");
      }
      if (packings.size() >= 2) {
        const auto* a0 = find(rows, "DEM " + small.label, est, 0.25);
        const auto* a1 = find(rows, "DEM " + big.label, est, 0.25);
        if (a0 && a1) {
          const bool closer = std::abs(a1->analysis.n_delta.value + 2) < std::abs(a0->analysis.n_delta.value + 2);
          const bool apart = intervals_apart(a0->analysis.n_delta, a1->analysis.n_delta);
          report.verdict(est + " estimator, R_max/L ≈ 0.25: does s move towards -2 from " + small.label + " to " +
                             big.label + " (intervals apart)?",
                         closer && apart,
                         small.label + ": " + null_text(*a0) + "; " + big.label + ": " + null_text(*a1));
        }
      }
    }
    // Overall: the finite wall accounts for the DEM's anomaly when its shuffle null (same walls,
    // same estimator) is not distinguishable from it.
    {
      const auto* d = find(rows, "DEM " + big.label, "paper", 0.25);
      const NullTest* t = d ? find_null_test(d->analysis, "shuffle") : nullptr;
      if (d && t)
        report.verdict(
            "Paper estimator, largest N, R_max/L ≈ 0.25: does the finite wall account for the DEM's whole "
            "anomaly (shuffle null p >= 0.05 for both s and t)?",
            t->n_delta.p_value >= 0.05 && t->sigma_r.p_value >= 0.05, null_text(*d));
    }
    out.commit(report);
  });
}
