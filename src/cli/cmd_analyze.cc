// granforce analyze: pressure-cell statistics, exponents with intervals, and C(r) of pooled walls.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "src/analysis_json.h"
#include "src/atomic_file.h"
#include "src/cell_statistics.h"
#include "src/cli/commands.h"
#include "src/correlation.h"
#include "src/field_csv.h"
#include "src/figures.h"
#include "src/json_summary.h"

namespace granforce::cli {
namespace {

struct AnalyzeArgs {
  std::vector<std::string> files;
  double r_min = 1, r_max = 10, r_step = 0.25, alpha = 0;
  std::string cells = "paper";
  int bootstrap = 1000;
  std::uint64_t seed = 1;
  double corr_bin = 0.5, corr_max = 20;
  std::string json, out = "analysis";
  int threads = 0;
  bool figures = true;
};

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// The one-screen summary for a person at the end of a run (the JSON has everything; this says
// what it means): the inputs, the two exponents against the CLT with a verdict from the interval,
// the cells at both ends of the grid, the reach of the correlation, the outputs and the next step.
std::string verdict(const ExponentEstimate& e, double clt, int resamples) {
  if (resamples == 0 || !std::isfinite(e.ci_low) || !std::isfinite(e.ci_high))
    return "no interval (--bootstrap 0)";
  if (e.ci_low <= clt && clt <= e.ci_high) return "consistent with the CLT (inside the interval)";
  // Both CLT exponents are negative: a larger value is a shallower power law.
  return std::string("differs from the CLT: ") + (e.value > clt ? "shallower" : "steeper") +
         " (CLT outside the interval)";
}

void print_summary(const AnalyzeArgs& a, std::size_t walls, const CellAnalysis& res,
                   const std::vector<CorrelationBin>& corr) {
  std::printf("\ngranforce analyze: summary\n");
  std::printf("  input     %zu wall(s), %ld contacts, %ld cell centres; <f> = %.4g, sigma_f/<f> = %.3g\n", walls,
              res.contacts, res.centres, res.force_mean, res.force_sigma / res.force_mean);
  std::printf("  cells     %s, R* = %g .. %g step %g (%zu radii), alpha = %g%s\n", a.cells.c_str(), a.r_min, a.r_max,
              a.r_step, res.radii.size(), a.alpha, a.alpha == 0 ? " (delta_alpha: half range)" : "");
  std::printf("\n  %-28s %-10s  %-18s %4s  %s\n", "law", "measured", "95 % interval", "CLT", "verdict");
  const auto row = [&](const char* law, const char* sym, const ExponentEstimate& e, double clt) {
    char value[32], ci[48];
    std::snprintf(value, sizeof value, "%s = %.3f", sym, e.value);
    std::snprintf(ci, sizeof ci, "[%.3f, %.3f]", e.ci_low, e.ci_high);
    std::printf("  %-28s %-10s  %-18s %4g  %s\n", law, value, ci, clt, verdict(e, clt, res.resamples).c_str());
  };
  row("<n> ~ (delta_alpha/mu_P)^s", "s", res.n_delta, -2.0);
  row("sigma_P/mu_P ~ R*^t", "t", res.sigma_r, -1.0);
  std::printf("  interval: percentile bootstrap over %ld %s, %d resamples (least squares, too narrow: "
              "s [%.3f, %.3f], t [%.3f, %.3f])\n",
              res.resampling_units, res.resampling.c_str(), res.resamples, res.n_delta.lsq_ci_low,
              res.n_delta.lsq_ci_high, res.sigma_r.lsq_ci_low, res.sigma_r.lsq_ci_high);
  if (!res.radii.empty()) {
    std::printf("\n");
    for (const RadiusStatistics* r : {&res.radii.front(), &res.radii.back()}) {
      char sigma[48];
      std::snprintf(sigma, sizeof sigma, "%.3g (CLT %.3g)", r->sigma_rel, r->clt_sigma_rel);
      std::printf("  R* = %-5g <n> = %-8.4g sigma_P/mu_P = %-18s delta_alpha/mu_P = %.3g (CLT %.3g)\n", r->r_star,
                  r->mean_n, sigma, r->delta_rel, r->clt_delta_rel);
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
    std::printf("  C(r*)     1 - C = %.3g +- %.2g at r* = %g; |1 - C| > 2 standard errors in %d of %d bins up to "
                "r* = %g (~5 %% by chance)\n",
                1 - first->c, first->c_stderr, first->r_star, outside, bins, a.corr_max);
  std::printf("\n  outputs   %s/: summary.json, cells.csv, correlation.csv%s\n", a.out.c_str(),
              a.figures ? ", cells.png, correlation.png" : "");
  // The same walls: --from DIR when they are a packing directory's wall-*.csv, else the files.
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(a.files.front()).parent_path();
  bool packing = a.files.size() > 1;
  for (const auto& f : a.files)
    packing = packing && fs::path(f).parent_path() == dir && fs::path(f).filename().string().rfind("wall-", 0) == 0;
  if (packing) {  // --from takes every wall-*.csv there: only when those are exactly the inputs
    std::size_t in_dir = 0;
    for (const auto& e : fs::directory_iterator(dir.empty() ? fs::path(".") : dir))
      in_dir += e.path().extension() == ".csv" && e.path().filename().string().rfind("wall-", 0) == 0;
    packing = in_dir == a.files.size();
  }
  std::string files;
  for (const auto& f : a.files) files += " " + f;
  if (packing) files = " --from " + (dir.empty() ? std::string(".") : dir.string());
  std::printf("  next      granforce design-cell%s --tolerance 0.05 --confidence 0.95\n"
              "            (the cell size for a reading within +-5 %% of the mean pressure, 95 %% of the time)\n",
              files.c_str());
}

void run(const AnalyzeArgs& a) {
  if (a.threads > 0) omp_set_num_threads(a.threads);
  ensure_directory(a.out);
  const auto walls = read_field_csvs(a.files);
  AnalysisOptions opt;
  opt.cells.r_min = a.r_min;
  opt.cells.r_max = a.r_max;
  opt.cells.r_step = a.r_step;
  opt.cells.cells = parse_cell_estimator(a.cells);
  opt.alpha = a.alpha;
  opt.bootstrap = a.bootstrap;
  opt.seed = a.seed;
  std::fprintf(stderr, "analyze: %zu wall(s), estimator %s, R* %g..%g step %g, alpha %g\n", walls.size(),
               a.cells.c_str(), a.r_min, a.r_max, a.r_step, a.alpha);
  const CellAnalysis res = analyse_pressure_cells(walls, opt);
  CorrelationOptions copt;
  copt.corr_bin = a.corr_bin;
  copt.corr_max = a.corr_max;
  copt.r_max_cells = a.r_max;
  const auto corr = correlation_function(walls, copt);

  namespace fs = std::filesystem;
  const std::string cells_csv = (fs::path(a.out) / "cells.csv").string();
  const std::string corr_csv = (fs::path(a.out) / "correlation.csv").string();
  write_atomically(cells_csv, [&](std::ostream& o) {
    o << "# estimator = " << a.cells << "\n# alpha = " << num(a.alpha) << "\n# seed = " << a.seed << "\n";
    o << "r_star,cells,mean_n,var_n,mu_p,sigma_p,delta_alpha,delta_rel,sigma_rel,clt_sigma_rel,clt_delta_rel,"
         "compound_sigma_p\n";
    for (const auto& r : res.radii)
      o << num(r.r_star) << ',' << r.cells << ',' << num(r.mean_n) << ',' << num(r.var_n) << ',' << num(r.mu_p)
        << ',' << num(r.sigma_p) << ',' << num(r.delta_alpha) << ',' << num(r.delta_rel) << ','
        << num(r.sigma_rel) << ',' << num(r.clt_sigma_rel) << ',' << num(r.clt_delta_rel) << ','
        << num(r.compound_sigma_p) << '\n';
  });
  write_atomically(corr_csv, [&](std::ostream& o) {
    o << "r_star,pairs,c,c_stderr,one_minus_c\n";
    for (const auto& c : corr)
      o << num(c.r_star) << ',' << c.pairs << ',' << num(c.c) << ',' << num(c.c_stderr) << ',' << num(1 - c.c)
        << '\n';
  });

  Json j = analysis_to_json(walls, a.files, opt, copt, res, corr);
  j["outputs"] = {{"cells", cells_csv}, {"correlation", corr_csv}};
  write_json((fs::path(a.out) / "summary.json").string(), j);
  if (!a.json.empty()) write_json(a.json, j);

  if (a.figures) {
    const std::string body = R"(set datafile separator ','
set multiplot layout 1,2 title 'granforce analyze: )" + a.cells + " cells, α = " + num(a.alpha) + R"('
set logscale xy
set key top right
set xlabel 'δ_α / μ_P'
set ylabel '⟨n⟩'
set title sprintf('⟨n⟩ ∝ δ_α^{%.3f}   95%% CI [%.3f, %.3f]   (CLT: -2)', )" +
                             num(res.n_delta.value) + "," + num(res.n_delta.ci_low) + "," +
                             num(res.n_delta.ci_high) + R"()
plot 'cells.csv' skip 3 using 8:3 with points pt 7 title 'measured', \
     'cells.csv' skip 3 using 11:3 with lines lw 2 title 'CLT, eq. (9)'
set xlabel 'R^* = R / r_{max}'
set ylabel 'σ_P / μ_P'
set title sprintf('σ_P/μ_P ∝ R^{*%.3f}   95%% CI [%.3f, %.3f]   (CLT: -1)', )" +
                             num(res.sigma_r.value) + "," + num(res.sigma_r.ci_low) + "," +
                             num(res.sigma_r.ci_high) + R"()
plot 'cells.csv' skip 3 using 1:9 with points pt 7 title 'measured', \
     'cells.csv' skip 3 using 1:10 with lines lw 2 title 'CLT', \
     'cells.csv' skip 3 using 1:($12/$5) with lines dt 2 title 'compound iid'
unset multiplot)";
    render_figure(a.out, "cells", body);
    const std::string cbody = R"(set datafile separator ','
set logscale y
set xlabel 'r^* = r / r_{max}'
set ylabel '|1 - C(r^*)|'
set title 'Force correlation (reference paper, Fig. 8)'
plot 'correlation.csv' skip 1 using 1:(abs($5)) with linespoints pt 7 title '|1 - C|', \
     'correlation.csv' skip 1 using 1:4 with lines dt 2 title 'stderr of C')";
    render_figure(a.out, "correlation", cbody, 700, 500);
  }
  print_summary(a, walls.size(), res, corr);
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
  c->add_option("--bootstrap", args->bootstrap, "bootstrap resamples for the exponent intervals")
      ->capture_default_str();
  c->add_option("--seed", args->seed, "seed of the bootstrap and the independent-cell selection")
      ->capture_default_str();
  c->add_option("--corr-bin", args->corr_bin, "bin width of C(r), in r_max")->capture_default_str();
  c->add_option("--corr-max", args->corr_max, "largest r* of C(r)")->capture_default_str();
  c->add_option("--json", args->json, "also write the JSON summary here");
  c->add_option("--out", args->out, "output directory")->capture_default_str();
  c->add_option("--threads", args->threads, "OpenMP threads (0: default)");
  c->add_flag("!--no-figures", args->figures, "skip the gnuplot figures");
  c->callback([args] { run(*args); });
}

}  // namespace granforce::cli
