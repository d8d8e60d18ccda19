// granforce analyze: pressure-cell statistics, exponents with intervals, and C(r) of pooled walls.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "models/null_ensembles.h"
#include "src/analysis_json.h"
#include "src/atomic_file.h"
#include "src/cell_statistics.h"
#include "cli/commands.h"
#include "cli/guards.h"
#include "command_line/option_checks.h"
#include "src/correlation.h"
#include "src/field_csv.h"
#include "src/figures.h"
#include "src/json_summary.h"
#include "src/output_set.h"
#include "src/text.h"
#include "src/exponent_scan.h"

namespace granforce::cli {
namespace {

struct AnalyzeArgs {
  std::vector<std::string> files;
  double r_min = 1, r_max = 10, r_step = 0.25, alpha = 0;
  std::string cells = "paper";
  long max_cells_per_wall = 0;
  int bootstrap = 200;
  double n_min = 5;
  std::string nulls;
  int ensemble = 99;
  std::uint64_t seed = 1;
  double corr_bin = 0.5, corr_max = 20;
  bool corr_max_given = false;
  std::string json, out = "analysis";
  int threads = 0;
  bool figures = true;
};

// "-1.873 [-1.950, -1.796]", or "-1.873 (no interval: why)".
std::string interval_text(const ExponentEstimate& e) {
  if (e.has_interval) return format_estimate(e, 4);
  return fixed(e.value, 4) + " (no interval: " + e.no_interval + ")";
}

// A figure title: "s = -1.873, 95% CI [-1.95, -1.80]" (gnuplot-safe: no quotes).
std::string title(const std::string& what, const ExponentEstimate& e) {
  if (!e.has_interval) return what + " = " + fixed(e.value, 3) + "   (no interval)";
  return what + " = " + fixed(e.value, 3) + "   95% CI [" + fixed(e.ci_low, 3) + ", " + fixed(e.ci_high, 3) + "]";
}

// The one-screen summary for a person at the end of a run (the JSON has everything; this says
// what it means): the inputs, the two exponents with their calibrated intervals, the verdict
// against each same-position null (the CLT is shown, not tested: on a finite wall iid forces
// already differ from it), the cells at both ends of the grid, the reach of the correlation, the
// outputs and the next step.
void print_summary(const AnalyzeArgs& a, std::size_t walls, const CellAnalysis& res,
                   const std::vector<CorrelationBin>& corr, double corr_max) {
  std::printf("\ngranforce analyze: summary\n");
  std::printf("  input     %zu wall(s), %ld contacts; %ld cells used of %ld centres; <f> = %.4g, sigma_f/<f> = %.3g\n",
              walls, res.contacts, res.cells_used, res.centres, res.force_mean, res.force_sigma / res.force_mean);
  std::printf("  cells     %s, R* = %g .. %g step %g, alpha = %g; fit from R* = %g (<n> >= %g), %d radii\n",
              a.cells.c_str(), a.r_min, a.r_max, a.r_step, a.alpha, res.fit_start_r_star, res.n_min, res.fit_points);
  std::printf("\n  %-28s %-30s %s\n", "law", "measured [95 % interval]", "CLT");
  std::printf("  %-28s %-30s %s\n", "<n> ~ (delta_alpha/mu_P)^s", interval_text(res.n_delta).c_str(), "-2");
  std::printf("  %-28s %-30s %s\n", "sigma_P/mu_P ~ R*^t", interval_text(res.sigma_r).c_str(), "-1");
  for (const auto& t : res.null_tests) {
    auto word = [](double p) { return p < 0.05 ? "differs" : "consistent"; };
    std::printf("  vs %-9s s: %s (p = %.3f)   t: %s (p = %.3f)   [%d realisations of %zu fields]\n", t.model.c_str(),
                word(t.n_delta.p_value), t.n_delta.p_value, word(t.sigma_r.p_value), t.sigma_r.p_value, t.realisations,
                walls);
  }
  if (res.null_tests.empty())
    std::printf("  (no null test asked: --null shuffle,fixed-sum,iid,grf gives the verdicts)\n");
  if (!res.radii.empty()) {
    std::printf("\n");
    for (const RadiusStatistics* r : {&res.radii.front(), &res.radii.back()}) {
      const std::string sigma = display(r->sigma_rel, 3) + " (CLT " + display(r->clt_sigma_rel, 3) + ")";
      std::printf("  R* = %-5g <n> = %-8.4g sigma_P/mu_P = %-18s n/N = %.3g\n", r->r_star, r->mean_n, sigma.c_str(),
                  r->covered_fraction);
    }
  }
  // C(r) at the nearest distance, and how many bins stray from "no correlation" (1 - C = 0) by
  // more than 2 standard errors: about 5 % of them would by chance alone.
  const CorrelationBin* first = nullptr;
  int bins = 0, outside = 0;
  for (const auto& c : corr) {
    if (c.pairs == 0 || !std::isfinite(c.c) || !std::isfinite(c.c_stderr)) continue;
    if (!first) first = &c;
    ++bins;
    if (std::abs(1 - c.c) > 2 * c.c_stderr) ++outside;
  }
  if (first)
    std::printf(
        "  C(r*)     1 - C = %.3g +- %.2g at r* = %g; |1 - C| > 2 standard errors in %d of %d bins up to "
        "r* = %g (~5 %% by chance)\n",
        1 - first->c, first->c_stderr, first->r_star, outside, bins, corr_max);
  std::printf("\n  outputs   %s/: summary.json, cells.csv, correlation.csv%s\n", a.out.c_str(),
              a.figures ? ", cells.png, correlation.png" : "");
  std::string files;
  for (const auto& f : a.files) files += " " + f;
  std::printf(
      "  next      granforce design-cell%s --tolerance 0.05 --confidence 0.95\n"
      "            (the cell size for a reading within +-5 %% of the mean pressure, 95 %% of the time)\n",
      files.c_str());
}

void run(const AnalyzeArgs& a) {
  if (a.threads > 0) omp_set_num_threads(a.threads);
  OutputSet set("--out", a.out);
  for (const auto& f : a.files) set.check_input(f);
  if (!a.json.empty()) set.check_extra("--json", a.json);
  check_analysis_size(a.r_min, a.r_max, a.r_step, a.bootstrap, a.corr_bin, a.corr_max);
  const auto walls = read_field_csvs(a.files);
  for (std::size_t i = 0; i < walls.size(); ++i) require_some_force(walls[i], a.files[i]);
  AnalysisOptions opt;
  opt.cells.r_min = a.r_min;
  opt.cells.r_max = a.r_max;
  opt.cells.r_step = a.r_step;
  opt.cells.cells = parse_cell_estimator(a.cells);
  opt.cells.max_cells_per_wall = a.max_cells_per_wall;
  opt.alpha = a.alpha;
  opt.bootstrap = a.bootstrap;
  opt.n_min = a.n_min;
  opt.seed = a.seed;
  opt.interval_model = interval_model_factory();
  if (!a.nulls.empty()) opt.nulls = parse_null_list(a.nulls);
  opt.ensemble = a.ensemble;
  opt.progress = true;
  std::fprintf(stderr, "analyze: %zu wall(s), estimator %s, R* %g..%g step %g, alpha %g\n", walls.size(),
               a.cells.c_str(), a.r_min, a.r_max, a.r_step, a.alpha);
  const CellAnalysis res = analyse_pressure_cells(walls, opt);
  CorrelationOptions copt;
  copt.corr_bin = a.corr_bin;
  copt.corr_max = a.corr_max;
  // On a periodic wall C(r) stops at half the period (a pair would meet itself beyond it): the
  // default 20 is lowered to it there; a --corr-max beyond it is refused by correlation_function.
  if (!a.corr_max_given)
    for (const auto& w : walls)
      if (w.wall.periodic) copt.corr_max = std::min(copt.corr_max, 0.5 * std::min(w.wall.lx, w.wall.ly) / w.wall.r_max);
  copt.r_max_cells = a.r_max;
  std::fprintf(stderr, "analyze: C(r) to r* = %g\n", copt.corr_max);
  const auto corr = correlation_function(walls, copt);

  namespace fs = std::filesystem;
  const std::string cells_csv = (fs::path(a.out) / "cells.csv").string();
  const std::string corr_csv = (fs::path(a.out) / "correlation.csv").string();
  set.write("cells.csv", [&](std::ostream& o) { o << to_csv(res, opt); });
  set.write("correlation.csv", [&](std::ostream& o) { o << to_csv(corr); });

  Json j = analysis_to_json(walls, a.files, opt, a.nulls, copt, res, corr);
  j["outputs"] = {{"cells", cells_csv}, {"correlation", corr_csv}};
  if (a.figures) {
    const std::string body = R"(set datafile separator ','
set multiplot layout 1,2 title 'granforce analyze: )" +
                             a.cells + " cells, α = " + display(a.alpha, 10) + R"('
set logscale xy
set key top right
set xlabel 'δ_α / μ_P'
set ylabel '⟨n⟩'
set title ')" + title("⟨n⟩ ∝ δ_α^{s}: s", res.n_delta) +
                             R"( (CLT: -2)'
plot 'cells.csv' skip 3 using 8:($15 > 0 ? $3 : 1/0) with points pt 7 title 'measured (fitted)', \
     'cells.csv' skip 3 using 8:($15 > 0 ? 1/0 : $3) with points pt 6 title '⟨n⟩ < n_{min}', \
     'cells.csv' skip 3 using 11:3 with lines lw 2 title 'CLT, eq. (9)'
set xlabel 'R^* = R / r_{max}'
set ylabel 'σ_P / μ_P'
set title ')" + title("σ_P/μ_P ∝ R^{*t}: t", res.sigma_r) +
                             R"( (CLT: -1)'
plot 'cells.csv' skip 3 using 1:9 with points pt 7 title 'measured', \
     'cells.csv' skip 3 using 1:10 with lines lw 2 title 'CLT', \
     'cells.csv' skip 3 using 1:13 with lines dt 3 lw 2 title 'CLT × finite population', \
     'cells.csv' skip 3 using 1:($12/$5) with lines dt 2 title 'compound iid'
unset multiplot)";
    set.figure("cells", body);
    const std::string cbody = R"(set datafile separator ','
set logscale y
set xlabel 'r^* = r / r_{max}'
set ylabel '|1 - C(r^*)|'
set title 'Force correlation (reference paper, Fig. 8)'
plot 'correlation.csv' skip 1 using 1:(abs($5)) with linespoints pt 7 title '|1 - C|', \
     'correlation.csv' skip 1 using 1:4 with lines dt 2 title 'stderr of C')";
    set.figure("correlation", cbody, 700, 500);
  }
  set.commit(j);
  std::printf(
      "n_delta_exponent %s  sigma_r_exponent %s  (%s cells: %ld used of %ld centres; fit from R* = %g, "
      "<n> >= %g)\n",
      interval_text(res.n_delta).c_str(), interval_text(res.sigma_r).c_str(), a.cells.c_str(), res.cells_used,
      res.centres, res.fit_start_r_star, res.n_min);
  if (!res.interval_method.empty())
    std::printf("interval: %s (%d realisations)\n", res.interval_method.c_str(), res.interval_realisations);
  for (const auto& t : res.null_tests)
    std::printf("null %-9s (%d realisations): s p = %.3f (null %.3f ± %.3f), t p = %.3f (null %.3f ± %.3f)\n",
                t.model.c_str(), t.realisations, t.n_delta.p_value, t.n_delta.mean, t.n_delta.sd, t.sigma_r.p_value,
                t.sigma_r.mean, t.sigma_r.sd);
  std::printf("a cell at R*_max holds %.1f %% of a wall's contacts\n", 100 * res.covered_fraction);
  for (const auto& w : res.warnings) std::printf("warning: %s\n", w.c_str());
  print_summary(a, walls.size(), res, corr, copt.corr_max);
}

}  // namespace

void add_analyze_command(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* c = app.add_subcommand("analyze", "Pressure-cell statistics, exponents and C(r) of wall fields");
  c->add_option("files", args->files, "wall force field CSV files (pooled; a cell never spans two)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--r-min", args->r_min, "smallest cell radius R*")->capture_default_str();
  c->add_option("--r-max", args->r_max, "largest cell radius R*_max (also fixes the centres)")->capture_default_str();
  c->add_option("--r-step", args->r_step, "radius step")->capture_default_str();
  c->add_option("--alpha", args->alpha, "1 - confidence of the interval delta_alpha (0: half range)")
      ->capture_default_str();
  c->add_option("--cells", args->cells, "estimator: paper (overlapping) or independent (non-overlapping)")
      ->capture_default_str();
  c->add_option("--max-cells-per-wall", args->max_cells_per_wall,
                "paper cells: at most this many per wall, a seeded uniform subset of its centres (0: all; "
                "for big periodic walls, where every contact is a centre)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c->add_option("--bootstrap", args->bootstrap,
                "realisations of the interval model (parametric bootstrap on the same positions; >= 100, 0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c->add_option("--n-min", args->n_min, "fit the exponents over radii whose mean count <n> >= n-min")
      ->capture_default_str();
  c->add_option("--null", args->nulls, "same-position null ensembles, comma-separated: shuffle,fixed-sum,iid,grf");
  c->add_option("--ensemble", args->ensemble, "realisations per null model")->capture_default_str();
  c->add_option("--seed", args->seed, "seed of the interval and null realisations and the independent-cell selection")
      ->capture_default_str()
      ->check(seed_check());
  c->add_option("--corr-bin", args->corr_bin, "bin width of C(r), in r_max")->capture_default_str();
  c->add_option("--corr-max", args->corr_max,
                "largest r* of C(r) (default 20; on a periodic wall at most half the period)")
      ->each([args](const std::string&) { args->corr_max_given = true; });
  c->add_option("--json", args->json, "also write the JSON summary here");
  c->add_option("--out", args->out, "output directory")->capture_default_str();
  c->add_option("--threads", args->threads, "OpenMP threads (0: default)");
  c->add_flag("!--no-figures", args->figures, "skip the gnuplot figures");
  c->callback([args] { run(*args); });
}

}  // namespace granforce::cli
