#include "src/exponent_scan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <sstream>

#include "src/text.h"

namespace granforce {

double mean_wall_length(const std::vector<WallForceField>& walls) {
  double s = 0;
  for (const auto& w : walls) s += std::sqrt(w.wall.lx * w.wall.ly) / w.wall.r_max;
  return walls.empty() ? 0 : s / static_cast<double>(walls.size());
}

namespace {
// The model `factory` builds for these walls, built now, once for every row of the scan. A
// model that cannot be built fails each row with the same message, as it did when every row
// built its own.
ForceEnsembleFactory built_once(const ForceEnsembleFactory& factory, const std::vector<WallForceField>& walls) {
  if (!factory) return factory;
  try {
    std::shared_ptr<const ForceEnsemble> model = factory(walls);
    return [model](const std::vector<WallForceField>&) { return model; };
  } catch (...) {
    const std::exception_ptr failure = std::current_exception();
    return [failure](const std::vector<WallForceField>&) -> std::shared_ptr<const ForceEnsemble> {
      std::rethrow_exception(failure);
    };
  }
}
}  // namespace

std::vector<ExponentScanRow> exponent_scan(const std::vector<WallForceField>& walls, const std::string& label,
                                           const std::vector<double>& r_max_list,
                                           const std::vector<CellEstimator>& estimators, const AnalysisOptions& base) {
  std::vector<ExponentScanRow> rows;
  const double length = mean_wall_length(walls);
  // Every row analyses the same walls with the same models and seed: the models are fitted once
  // and each realisation is drawn once (src/realisation_store.h), with the bytes of a row-by-row run.
  AnalysisOptions shared = base;
  RealisationStore store(kScanStoreBytes);
  if (!shared.realisations) shared.realisations = &store;
  if (shared.bootstrap > 0) shared.interval_model = built_once(shared.interval_model, walls);
  for (auto& n : shared.nulls) n = built_once(n, walls);
  for (double r_max : r_max_list)
    for (CellEstimator est : estimators) {
      ExponentScanRow row;
      row.label = label;
      row.r_max_cells = r_max;
      row.wall_length = length;
      row.estimator = to_string(est);
      AnalysisOptions a = shared;
      a.cells.r_max = r_max;
      a.cells.cells = est;
      try {
        row.analysis = analyse_pressure_cells(walls, a);
      } catch (const std::exception& e) {
        row.error = e.what();
      }
      std::fprintf(stderr, "scan: %s R*_max = %g (R_max/L = %.3f) %s: %s\n", label.c_str(), r_max, row.r_max_over_l(),
                   row.estimator.c_str(),
                   row.error.empty() ? ("n-delta " + format_estimate(row.analysis.n_delta) + ", sigma-R " +
                                        format_estimate(row.analysis.sigma_r))
                                           .c_str()
                                     : ("FAILED: " + row.error).c_str());
      rows.push_back(std::move(row));
    }
  return rows;
}

std::string format_estimate(const ExponentEstimate& e, int decimals) {
  if (!e.has_interval) return fixed(e.value, decimals) + " (no interval)";
  return fixed(e.value, decimals) + " [" + fixed(e.ci_low, decimals) + ", " + fixed(e.ci_high, decimals) + "]";
}

std::string format_null_p(const CellAnalysis& a, const std::string& model, bool n_delta) {
  for (const auto& t : a.null_tests)
    if (t.model == model) {
      const auto& s = n_delta ? t.n_delta : t.sigma_r;
      return fixed(s.p_value, 3) + " (null " + fixed(s.mean, 3) + " ± " + fixed(s.sd, 3) + ")";
    }
  return "—";
}

const NullTest* find_null_test(const CellAnalysis& a, const std::string& model) {
  for (const auto& t : a.null_tests)
    if (t.model == model) return &t;
  return nullptr;
}

namespace {
std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) o += c == '"' ? '\'' : c;
  return o + "\"";
}
}  // namespace

std::string exponent_scan_csv(const std::vector<ExponentScanRow>& rows, bool header) {
  std::ostringstream o;
  o.precision(10);
  if (header)
    o << "label,estimator,r_max_cells,wall_length,r_max_over_l,centres,walls,n_delta,n_delta_low,n_delta_high,"
         "sigma_r,sigma_r_low,sigma_r_high,error,cells_used,covered_fraction,n_delta_p_shuffle,sigma_r_p_shuffle\n";
  for (const auto& r : rows) {
    const auto& a = r.analysis;
    o << quoted(r.label) << ',' << r.estimator << ',' << r.r_max_cells << ',' << r.wall_length << ','
      << r.r_max_over_l() << ',' << a.centres << ',' << a.walls << ',';
    if (r.error.empty())
      o << a.n_delta.value << ',' << a.n_delta.ci_low << ',' << a.n_delta.ci_high << ',' << a.sigma_r.value << ','
        << a.sigma_r.ci_low << ',' << a.sigma_r.ci_high << ",\"\"";
    else
      o << "nan,nan,nan,nan,nan,nan," << quoted(r.error);
    const NullTest* t = find_null_test(a, "shuffle");
    o << ',' << a.cells_used << ',' << a.covered_fraction << ',' << (t ? t->n_delta.p_value : kNoValue) << ','
      << (t ? t->sigma_r.p_value : kNoValue) << "\n";
  }
  return o.str();
}

std::string radius_scan_csv(const std::vector<ExponentScanRow>& rows, bool header) {
  std::ostringstream o;
  o.precision(10);
  if (header)
    o << "label,estimator,r_max_cells,r_star,cells,mean_n,mu_p,sigma_p,sigma_rel,delta_rel,clt_sigma_rel,"
         "clt_delta_rel\n";
  for (const auto& r : rows)
    for (const auto& s : r.analysis.radii)
      o << quoted(r.label) << ',' << r.estimator << ',' << r.r_max_cells << ',' << s.r_star << ',' << s.cells << ','
        << s.mean_n << ',' << s.mu_p << ',' << s.sigma_p << ',' << s.sigma_rel << ',' << s.delta_rel << ','
        << s.clt_sigma_rel << ',' << s.clt_delta_rel << '\n';
  return o.str();
}

std::string exponent_scan_markdown(const std::vector<ExponentScanRow>& rows) {
  std::vector<std::string> nulls;
  for (const auto& r : rows)
    for (const auto& t : r.analysis.null_tests)
      if (std::find(nulls.begin(), nulls.end(), t.model) == nulls.end()) nulls.push_back(t.model);
  std::ostringstream o;
  o << "| walls | estimator | R*_max | R_max/L | cells | n/N at R*_max | n ∝ δ^s: s [95 % CI] | σ_P/μ_P ∝ R^t: t [95 % "
       "CI] |";
  for (const auto& n : nulls) o << " p(s) vs " << n << " | p(t) vs " << n << " |";
  o << "\n| --- | --- | ---: | ---: | ---: | ---: | --- | --- |";
  for (size_t i = 0; i < nulls.size(); ++i) o << " ---: | ---: |";
  o << "\n";
  for (const auto& r : rows) {
    o << "| " << r.label << " | " << r.estimator << " | " << display(r.r_max_cells, 6) << " | "
      << fixed(r.r_max_over_l(), 3) << " | ";
    if (!r.error.empty()) {
      o << "| | failed: " << r.error << " | |";
      for (size_t i = 0; i < nulls.size(); ++i) o << " | |";
      o << "\n";
      continue;
    }
    const auto& a = r.analysis;
    o << a.cells_used << " | " << percent(a.covered_fraction, 1) << " | " << format_estimate(a.n_delta) << " | "
      << format_estimate(a.sigma_r) << " |";
    for (const auto& n : nulls) {
      const NullTest* t = find_null_test(a, n);
      if (!t) {
        o << " — | — |";
        continue;
      }
      o << ' ' << fixed(t->n_delta.p_value, 3) << " | " << fixed(t->sigma_r.p_value, 3) << " |";
    }
    o << "\n";
  }
  o << "\np: two-sided rank p-value of the walls' exponent among the null's realisations on the same positions "
       "(same estimator, grid, fit range and number of fields).\n";
  return o.str();
}

}  // namespace granforce
