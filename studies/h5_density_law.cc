// H5 density and contact law: how do the force PDF (the paper's Table 1), the exponents and the
// correlations change with the volume fraction ν and with the contact law?
//
// Provenance: DEM packings (dem::make_packing: growth protocol, FIRE to Ekin/Epot <= 1e-7, seed
// --seed, N = 8000 by default as in the paper, --particles to change, 20000 with --scale): linear spring-dashpot at
// ν in {0.64, 0.66, 0.68, 0.70} (--scale adds 0.72, 0.74), Hertz and hysteretic (Walton-Braun,
// k2 = 2 k1) at ν = 0.68. Cached in CACHE/dem-*/ (--cache, default OUT).
// Per packing: the eq. (2) fit and the q-model's C of all wall forces (src/fit fit_dem_directory:
// each wall normalised by its mean, Poisson deviance, errors from ceres::Covariance) written as the
// paper's Table 1 (table1.csv, table1.md); s and t at R*_max = 3 (paper estimator, 95 % bootstrap
// intervals over walls); C(r*) at r* = 1, 2, 4 and the first r* where |1 - C| falls below 0.02.
// Verdicts: does s differ between the lowest and the highest ν (intervals apart)? Does the fit's d
// rise with ν, as in the paper's Table 1 (d(ν_max) - d(ν_min) > 2 combined σ)? Do Hertz and
// hysteretic walls give s and t indistinguishable from the linear law at ν = 0.68?
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "src/atomic_file.h"
#include "src/cli/options.h"
#include "src/correlation.h"
#include "src/errors.h"
#include "src/exponent_scan.h"
#include "src/figures.h"
#include "src/fit/fit_table.h"
#include "src/study_report.h"
#include "studies/support/study_packings.h"

using namespace granforce;

namespace {

void write_text(const std::string& path, const std::string& text) {
  write_atomically(path, [&](std::ostream& o) { o << text; });
}

bool overlap(const ExponentEstimate& a, const ExponentEstimate& b) { return a.ci_low <= b.ci_high && b.ci_low <= a.ci_high; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"H5: force PDF fits (Table 1), exponents and correlations against ν and contact law"};
  std::string out = "out/h5_density_law", cache, forces = "walls";
  std::uint64_t seed = 1;
  int threads = 2, bootstrap = 1000;
  long particles = 0;
  bool scale = false;
  std::vector<double> nus;
  app.add_option("--out", out, "output directory")->capture_default_str();
  app.add_option("--cache", cache, "where packings are cached (default: --out)");
  app.add_option("--seed", seed, "DEM, fit and bootstrap seed")->capture_default_str()->check(granforce::cli::seed_check());
  app.add_option("--threads", threads, "DEM threads")->capture_default_str()->check(granforce::cli::at_least(1));
  app.add_option("--particles", particles, "N per packing (default 8000; 20000 with --scale)");
  app.add_option("--nu", nus, "volume fractions of the linear-law series");
  app.add_option("--forces", forces, "forces fitted: walls, bulk or both")->capture_default_str();
  app.add_option("--bootstrap", bootstrap, "resamples of the exponent intervals")->capture_default_str();
  app.add_flag("--scale", scale, "bigger run: N = 20000, ν up to 0.74");
  CLI11_PARSE(app, argc, argv);
  try {
    if (cache.empty()) cache = out;
    if (particles == 0) particles = scale ? 20000 : 8000;
    if (nus.empty()) nus = scale ? std::vector<double>{0.64, 0.66, 0.68, 0.70, 0.72, 0.74} : std::vector<double>{0.64, 0.66, 0.68, 0.70};
    ensure_directory(out);
    StudyReport report("h5_density_law", "H5: density and contact law",
                       "The force PDF sharpens with ν (the paper's Table 1: d grows), while the exponents and "
                       "correlations depend little on ν and on the contact law.");
    struct Run { std::string label, law; double nu_target; studies::StudyPacking p; };
    std::vector<Run> runs;
    auto make = [&](const std::string& law, double nu) {
      dem::DemOptions o;
      o.particles = particles;
      o.volume_fraction = nu;
      o.law.law = law;
      o.seed = seed;
      o.threads = threads;
      char b[64];
      std::snprintf(b, sizeof b, "%s ν=%.2f", law.c_str(), nu);
      runs.push_back({b, law, nu, studies::study_packing(cache, o)});
    };
    for (double nu : nus) make("lsd", nu);
    make("hertz", 0.68);
    make("hysteretic", 0.68);

    // Table 1.
    fit::PdfFitOptions fo;
    fo.seed = seed;
    std::vector<fit::TableRow> table;
    for (const auto& r : runs) {
      std::fprintf(stderr, "h5: fitting %s\n", r.label.c_str());
      table.push_back(fit::fit_dem_directory(r.p.dir, forces, fo));
    }
    fit::write_table_csv(out + "/table1.csv", table);
    fit::write_table_markdown(out + "/table1.md", table, forces);

    // Exponents and correlations.
    AnalysisOptions a;
    a.bootstrap = bootstrap;
    a.seed = seed;
    std::vector<ExponentScanRow> scan;
    std::ostringstream corr, summary;
    summary << "# label,law,nu,n_delta,n_delta_low,n_delta_high,sigma_r,sigma_r_low,sigma_r_high,one_minus_c_r1,"
               "one_minus_c_r2,one_minus_c_r4,decay_r,d,d_err,C,C_err\n";
    Json jr = Json::array();
    for (size_t i = 0; i < runs.size(); ++i) {
      const auto& r = runs[i];
      auto s = exponent_scan(r.p.walls, r.label, {3.0}, {CellEstimator::paper}, a);
      CorrelationOptions co;
      co.corr_max = 12;
      co.r_max_cells = 3;
      const auto c = correlation_function(r.p.walls, co);
      corr << "# " << r.label << "\n";
      double c1 = NAN, c2 = NAN, c4 = NAN, decay = NAN;
      for (const auto& b : c) {
        corr << b.r_star << ',' << b.pairs << ',' << b.c << ',' << b.c_stderr << ',' << 1 - b.c << '\n';
        if (std::abs(b.r_star - 1.25) < 0.26) c1 = 1 - b.c;
        if (std::abs(b.r_star - 2.25) < 0.26) c2 = 1 - b.c;
        if (std::abs(b.r_star - 4.25) < 0.26) c4 = 1 - b.c;
        if (std::isnan(decay) && b.r_star > 1 && std::abs(1 - b.c) < 0.02) decay = b.r_star;
      }
      corr << "\n\n";
      const auto& e = s[0].analysis;
      const auto& d = table[i].fitted.parameter("d");
      const auto& C = table[i].qmodel.parameters[0];
      summary << '"' << r.label << "\"," << r.law << ',' << r.p.volume_fraction << ',' << e.n_delta.value << ','
              << e.n_delta.ci_low << ',' << e.n_delta.ci_high << ',' << e.sigma_r.value << ',' << e.sigma_r.ci_low << ','
              << e.sigma_r.ci_high << ',' << c1 << ',' << c2 << ',' << c4 << ',' << decay << ',' << d.value << ','
              << d.std_error << ',' << C.value << ',' << C.std_error << '\n';
      if (i + 1 == nus.size()) summary << "\n\n";  // gnuplot block 0: the linear-law series
      jr.push_back({{"label", r.label}, {"law", r.law}, {"volume_fraction", r.p.volume_fraction}, {"packing", r.p.dir},
                    {"n_delta", {e.n_delta.value, e.n_delta.ci_low, e.n_delta.ci_high}},
                    {"sigma_r", {e.sigma_r.value, e.sigma_r.ci_low, e.sigma_r.ci_high}},
                    {"one_minus_c", {c1, c2, c4}}, {"decay_r_star", decay}, {"fit_d", {d.value, d.std_error}},
                    {"qmodel_C", {C.value, C.std_error}}, {"fit_trustworthy", table[i].fitted.trustworthy()}});
      scan.insert(scan.end(), s.begin(), s.end());
    }
    write_text(out + "/by_packing.csv", summary.str());
    write_text(out + "/correlation.csv", corr.str());
    write_text(out + "/exponents.csv", exponent_scan_csv(scan));
    report.parameters() = {{"seed", seed}, {"threads", threads}, {"particles", particles}, {"nu", nus},
                           {"forces", forces}, {"bootstrap", bootstrap}, {"r_max_cells", 3}};
    report.results()["packings"] = jr;

    const std::string head = "set datafile separator ','\nset xlabel 'ν'\nset offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
    render_figure(out, "exponents_vs_nu",
                  head + "set multiplot layout 1,2\nset ylabel 's'\nplot 'by_packing.csv' index 0 using 3:4:5:6 with yerrorlines title "
                         "'lsd', '' index 1 using 3:4:5:6 with yerrorbars pt 7 title 'hertz, hysteretic', -2 dt 2 title 'CLT'\n"
                         "set ylabel 't'\nplot 'by_packing.csv' index 0 using 3:7:8:9 with yerrorlines title 'lsd', '' index 1 "
                         "using 3:7:8:9 with yerrorbars pt 7 title 'hertz, hysteretic', -1 dt 2 title 'CLT'\nunset multiplot\n");
    render_figure(out, "fit_vs_nu",
                  head + "set multiplot layout 1,2\nset ylabel 'd (eq. 2)'\nplot 'by_packing.csv' index 0 using 3:14:15 with "
                         "yerrorlines title 'lsd'\nset ylabel 'C (q-model)'\nplot 'by_packing.csv' index 0 using 3:16:17 with "
                         "yerrorlines title 'lsd'\nunset multiplot\n");
    std::string pc = "set datafile separator ','\nset logscale y\nset xlabel 'r^*'\nset ylabel '1 - C(r^*)'\nplot ";
    for (size_t i = 0; i < runs.size(); ++i)
      pc += (i ? ", " : "") + std::string("'correlation.csv' index ") + std::to_string(i) +
            " using 1:($5 > 0 ? $5 : 1/0) with linespoints title '" + runs[i].label + "'";
    render_figure(out, "correlation_vs_nu", pc + "\n", 800, 500);
    {
      std::string order = "Fit table (eq. 2 and q-model, all wall forces; the paper's Table 1 below it). Rows in order:";
      for (size_t i = 0; i < runs.size(); ++i)
        order += std::string(i ? "," : "") + " " + runs[i].label + (table[i].fitted.trustworthy() ? "" : " (fit not trustworthy)");
      report.paragraph(order + ".");
    }
    {
      std::ifstream t(out + "/table1.md");
      std::stringstream ss;
      ss << t.rdbuf();
      report.paragraph(ss.str());
    }
    report.figure("fit_vs_nu.png", "Fitted d (eq. 2) and q-model C against ν (linear law), 1σ errors");
    report.figure("exponents_vs_nu.png", "s and t against ν (paper estimator, R*_max = 3, 95 % CIs)");
    report.figure("correlation_vs_nu.png", "1 - C(r*) per packing");
    report.table(exponent_scan_markdown(scan));

    // Verdicts.
    const size_t lo = 0, hi = nus.size() - 1;
    const auto &s_lo = scan[lo].analysis.n_delta, &s_hi = scan[hi].analysis.n_delta;
    report.verdict("Does s differ between ν = " + std::to_string(nus[lo]).substr(0, 4) + " and ν = " + std::to_string(nus[hi]).substr(0, 4) +
                       " (95 % intervals apart)?",
                   !overlap(s_lo, s_hi), "s = " + format_estimate(s_lo) + " and " + format_estimate(s_hi));
    const auto &d_lo = table[lo].fitted.parameter("d"), &d_hi = table[hi].fitted.parameter("d");
    const double dd = d_hi.value - d_lo.value, sd = std::hypot(d_lo.std_error, d_hi.std_error);
    char ev[200];
    std::snprintf(ev, sizeof ev, "d = %.4g ± %.2g at ν = %.3f, %.4g ± %.2g at ν = %.3f: difference %.3g σ", d_lo.value, d_lo.std_error,
                  runs[lo].p.volume_fraction, d_hi.value, d_hi.std_error, runs[hi].p.volume_fraction, dd / sd);
    report.verdict("Does the fit's d rise with ν as in the paper's Table 1 (by more than 2 combined σ)?", std::isfinite(sd) && dd > 2 * sd,
                   std::string(ev) + (table[lo].fitted.trustworthy() && table[hi].fitted.trustworthy()
                                          ? "; both fits trustworthy"
                                          : "; at least one of the two fits is not trustworthy (see table1.md), so its σ is not reliable"));
    size_t ref = 0;
    for (size_t i = 0; i < nus.size(); ++i)
      if (std::abs(nus[i] - 0.68) < 1e-9) ref = i;
    for (size_t i = nus.size(); i < runs.size(); ++i) {
      const auto &x = scan[i].analysis, &y = scan[ref].analysis;
      report.verdict("Are " + runs[i].law + " walls' s and t indistinguishable from the linear law's at ν = 0.68 (intervals overlap)?",
                     overlap(x.n_delta, y.n_delta) && overlap(x.sigma_r, y.sigma_r),
                     runs[i].law + ": s = " + format_estimate(x.n_delta) + ", t = " + format_estimate(x.sigma_r) + "; " + runs[ref].label +
                         ": s = " + format_estimate(y.n_delta) + ", t = " + format_estimate(y.sigma_r));
    }
    report.write(out);
    std::fprintf(stderr, "h5: wrote %s/report.md\n", out.c_str());
  } catch (const InputError& e) {
    std::fprintf(stderr, "h5_density_law: input error: %s\n", e.what());
    return 2;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "h5_density_law: numerical error: %s\n", e.what());
    return 3;
  }
  return 0;
}
