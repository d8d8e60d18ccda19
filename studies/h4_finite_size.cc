// H4 finite size: is the n ∝ δ^-1.5 anomaly a finite-wall effect (the paper's open question)?
//
// Provenance: DEM packings (dem::make_packing: ν = 0.68, linear spring-dashpot, growth, FIRE to
// Ekin/Epot <= 1e-7, seed --seed) at N = 2000, 8000 and 20000 (default; 100000 added with
// --scale), or the packings given by --from DIR... (directories with wall-*.csv and summary.json,
// e.g. from `granforce dem` or `granforce import lammps`). Packings are cached in CACHE/dem-*/
// (--cache, default OUT) and reused when their options match. On each packing's six walls the
// exponents s (<n> ∝ (δ_0/μ_P)^s) and t (σ_P/μ_P ∝ R*^t) are measured, with 95 % bootstrap
// intervals over walls, at R_max/L in {0.10, 0.15, 0.20, 0.25, 0.30} and at the fixed R*_max = 3,
// with both estimators; the same walls with their forces shuffled (one shuffle per wall, seeded)
// are the null that shares every geometric effect but no correlation.
// Verdicts: at the largest N and the smallest R_max/L, does the DEM's s still exclude -2? Does s
// move towards -2 from the smallest to the largest N at fixed R_max/L (intervals apart)? Does the
// shuffle null show an anomaly at the same R_max/L (an estimator/finite-wall effect)?
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>

#include "models/generator_table.h"
#include "src/atomic_file.h"
#include "src/cli/options.h"
#include "src/errors.h"
#include "src/exponent_scan.h"
#include "src/figures.h"
#include "src/rng.h"
#include "src/study_report.h"
#include "studies/support/study_packings.h"

using namespace granforce;

namespace {

void write_text(const std::string& path, const std::string& text) {
  write_atomically(path, [&](std::ostream& o) { o << text; });
}

std::vector<WallForceField> shuffled(const std::vector<WallForceField>& walls, std::uint64_t seed) {
  std::vector<WallForceField> out;
  const auto gen = make_generator("shuffle", GeneratorOptions{});
  for (size_t w = 0; w < walls.size(); ++w) {
    Rng rng = make_stream(seed, 1000 + w);
    out.push_back(gen->sample(walls[w], rng));
  }
  return out;
}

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
  CLI::App app{"H4: the exponents against R_max/L and against N (is the anomaly a finite-size effect?)"};
  std::string out = "out/h4_finite_size", cache;
  std::uint64_t seed = 1;
  int threads = 2, bootstrap = 1000;
  bool scale = false;
  std::vector<long> sizes;
  std::vector<std::string> from;
  app.add_option("--out", out, "output directory")->capture_default_str();
  app.add_option("--cache", cache, "where packings are cached (default: --out)");
  app.add_option("--seed", seed, "DEM, shuffle and bootstrap seed")->capture_default_str()->check(granforce::cli::seed_check());
  app.add_option("--threads", threads, "DEM threads")->capture_default_str()->check(granforce::cli::at_least(1));
  app.add_option("--sizes", sizes, "particle numbers (default 2000 8000 20000; --scale adds 100000)");
  app.add_option("--from", from, "packing directories (wall-*.csv, summary.json) instead of DEM runs")->check(CLI::ExistingDirectory);
  app.add_option("--bootstrap", bootstrap, "resamples of the exponent intervals")->capture_default_str();
  app.add_flag("--scale", scale, "bigger run: N up to 100000");
  CLI11_PARSE(app, argc, argv);
  try {
    if (cache.empty()) cache = out;
    if (sizes.empty()) sizes = scale ? std::vector<long>{2000, 8000, 20000, 100000} : std::vector<long>{2000, 8000, 20000};
    ensure_directory(out);
    StudyReport report("h4_finite_size", "H4: finite size",
                       "The anomaly (s > -2, t < -1) is a finite-wall effect: it shrinks as N grows at fixed R_max/L "
                       "and appears for shuffled forces on the same walls too.");
    struct Source { std::string label; long n; std::vector<WallForceField> walls; std::string dir; };
    std::vector<Source> packings;
    if (!from.empty()) {
      for (const auto& d : from) {
        auto p = studies::load_packing_dir(d);
        long n = 0;
        if (p.dem_summary.contains("particles")) n = p.dem_summary["particles"].get<long>();
        packings.push_back({"N=" + std::to_string(n) + " " + std::filesystem::path(d).filename().string(), n, p.walls, d});
      }
    } else {
      for (long n : sizes) {
        dem::DemOptions o;
        o.particles = n;
        o.volume_fraction = 0.68;
        o.seed = seed;
        o.threads = threads;
        auto p = studies::study_packing(cache, o);
        packings.push_back({"N=" + std::to_string(n), n, p.walls, p.dir});
      }
    }
    std::sort(packings.begin(), packings.end(), [](const Source& a, const Source& b) { return a.n < b.n; });
    AnalysisOptions a;
    a.bootstrap = bootstrap;
    a.seed = seed;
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
      for (const auto& lbl : {std::string("DEM"), std::string("shuffle")}) {
        const auto w = lbl == "DEM" ? p.walls : shuffled(p.walls, seed);
        auto r = exponent_scan(w, lbl + " " + p.label, r_list, {CellEstimator::paper, CellEstimator::independent}, a);
        rows.insert(rows.end(), r.begin(), r.end());
      }
      jp.push_back({{"label", p.label}, {"particles", p.n}, {"dir", p.dir}, {"wall_length_rmax", length}});
    }
    report.parameters() = {{"seed", seed}, {"threads", threads}, {"bootstrap", bootstrap}, {"sizes", sizes},
                           {"from", from}, {"volume_fraction", 0.68}, {"r_max_over_l", fractions}};
    report.results()["packings"] = jp;
    write_text(out + "/exponents.csv", exponent_scan_csv(rows));
    write_text(out + "/radii.csv", radius_scan_csv(rows));
    // Figures: s and t against R_max/L, one curve per (source, N), paper estimator; blocks per label.
    std::string blocks, ps = "set datafile separator ','\nset xlabel 'R_{max} / L'\nset key outside right\n";
    std::string plot_s = ps + "set ylabel 's  (<n> ∝ δ_0^s)'\nplot -2 with lines dt 2 lc 'black' title 'CLT'";
    std::string plot_t = ps + "set ylabel 't  (σ_P/μ_P ∝ R^t)'\nplot -1 with lines dt 2 lc 'black' title 'CLT'";
    int idx = 0;
    for (const auto& p : packings)
      for (const auto& lbl : {std::string("DEM"), std::string("shuffle")}) {
        std::vector<ExponentScanRow> sel;
        for (const auto& r : rows)
          if (r.label == lbl + " " + p.label && r.estimator == "paper" && r.error.empty()) sel.push_back(r);
        blocks += exponent_scan_csv(sel, false) + "\n\n";
        const std::string i = std::to_string(idx++), t = lbl + " " + p.label;
        plot_s += ", 'fig_blocks.csv' index " + i + " using 5:8:9:10 with yerrorlines title '" + t + "'";
        plot_t += ", 'fig_blocks.csv' index " + i + " using 5:11:12:13 with yerrorlines title '" + t + "'";
      }
    write_text(out + "/fig_blocks.csv", blocks);
    render_figure(out, "s_vs_rmax_over_l", plot_s + "\n", 900, 500);
    render_figure(out, "t_vs_rmax_over_l", plot_t + "\n", 900, 500);
    report.figure("s_vs_rmax_over_l.png", "n(δ) exponent s against R_max/L per N, DEM and shuffled forces (paper estimator, 95 % CIs)");
    report.figure("t_vs_rmax_over_l.png", "σ exponent t against R_max/L per N (paper estimator, 95 % CIs)");
    report.table(exponent_scan_markdown(rows));

    // Verdicts.
    const auto& big = packings.back();
    const auto& small = packings.front();
    for (const std::string est : {"paper", "independent"}) {
      const auto* r = find(rows, "DEM " + big.label, est, 0.0);
      if (r)
        report.verdict(est + " estimator, largest N (" + big.label + ") and smallest R_max/L (" + std::to_string(r->r_max_over_l()).substr(0, 5) +
                           "): does the DEM's s still exclude -2?",
                       excludes(r->analysis.n_delta, -2), "s = " + format_estimate(r->analysis.n_delta));
      const auto* rs = find(rows, "shuffle " + big.label, est, r ? r->r_max_over_l() : 0.0);
      if (rs)
        report.verdict(est + " estimator, same walls with shuffled forces: does s exclude -2 (an estimator/finite-wall anomaly)?",
                       excludes(rs->analysis.n_delta, -2), "shuffle s = " + format_estimate(rs->analysis.n_delta));
      if (packings.size() >= 2)
        for (double f : {0.25}) {
          const auto* a0 = find(rows, "DEM " + small.label, est, f);
          const auto* a1 = find(rows, "DEM " + big.label, est, f);
          if (!a0 || !a1) continue;
          const bool closer = std::abs(a1->analysis.n_delta.value + 2) < std::abs(a0->analysis.n_delta.value + 2);
          const bool apart = a1->analysis.n_delta.ci_low > a0->analysis.n_delta.ci_high || a0->analysis.n_delta.ci_low > a1->analysis.n_delta.ci_high;
          report.verdict(est + " estimator, R_max/L ≈ 0.25: does s move towards -2 from " + small.label + " to " + big.label + " (intervals apart)?",
                         closer && apart, small.label + ": s = " + format_estimate(a0->analysis.n_delta) + " at R_max/L = " +
                                              std::to_string(a0->r_max_over_l()).substr(0, 5) + "; " + big.label + ": s = " +
                                              format_estimate(a1->analysis.n_delta) + " at R_max/L = " + std::to_string(a1->r_max_over_l()).substr(0, 5));
        }
    }
    // Overall: a finite-size effect shows as the shuffle null sharing the anomaly at the same R_max/L,
    // or as the DEM's s approaching -2 with N; the anomaly is physics if neither holds and it persists.
    {
      const auto* d = find(rows, "DEM " + big.label, "paper", 0.25);
      const auto* n = find(rows, "shuffle " + big.label, "paper", 0.25);
      if (d && n) {
        report.verdict("Paper estimator, largest N, R_max/L ≈ 0.25: do shuffled forces on the same walls show an anomaly too (s excludes -2)?",
                       excludes(n->analysis.n_delta, -2), "shuffle s = " + format_estimate(n->analysis.n_delta));
        report.verdict("Paper estimator, largest N, R_max/L ≈ 0.25: does the finite wall account for the DEM's whole anomaly (the "
                       "shuffled null's interval contains the DEM's s)?",
                       !excludes(n->analysis.n_delta, d->analysis.n_delta.value),
                       "DEM s = " + format_estimate(d->analysis.n_delta) + ", shuffle s = " + format_estimate(n->analysis.n_delta));
      }
    }
    report.write(out);
    std::fprintf(stderr, "h4: wrote %s/report.md\n", out.c_str());
  } catch (const InputError& e) {
    std::fprintf(stderr, "h4_finite_size: input error: %s\n", e.what());
    return 2;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "h4_finite_size: numerical error: %s\n", e.what());
    return 3;
  }
  return 0;
}
