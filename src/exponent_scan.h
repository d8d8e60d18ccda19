// The two exponents of the paper (n ∝ δ_α^s, σ_P/μ_P ∝ R^t; src/cell_statistics.h) over a scan of
// R*_max values and estimators on one set of walls, with the tables the studies write.
//
// Why: the paper's exponents depend on R_max (the largest cell, which also fixes the centres: all
// contacts at least R_max from every edge) and on the wall size L; a finite-size question (H4),
// the density and contact-law study (H5) and the figures of the paper (H2) all read the same scan,
// so the anomaly is always stated with R_max/L beside it. Verdicts rank the walls' exponents among
// same-position null ensembles (AnalysisOptions::nulls), never against the CLT's -2 and -1.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "src/cell_statistics.h"

namespace granforce {

struct ExponentScanRow {
  std::string label;       // what the walls are (packing, source, ...)
  double r_max_cells = 0;  // R*_max of the cells
  double wall_length = 0;  // mean of the walls' sqrt(lx ly), in r_max units
  std::string estimator;
  CellAnalysis analysis;
  std::string error;  // non-empty when this R*_max or estimator failed (reported, not hidden)
  double r_max_over_l() const { return wall_length > 0 ? r_max_cells / wall_length : 0; }
};

// One row per (R*_max, estimator); radius grid from base.cells (r_min, r_step) up to each R*_max.
// An R*_max beyond what the walls allow gives a row with `error` set (not an exception). The
// interval model and the nulls are built once for the walls, and their realisations are kept
// across rows up to kScanStoreBytes (or in base.realisations, when given).
constexpr std::size_t kScanStoreBytes = std::size_t{1} << 30;
std::vector<ExponentScanRow> exponent_scan(const std::vector<WallForceField>& walls, const std::string& label,
                                           const std::vector<double>& r_max_list,
                                           const std::vector<CellEstimator>& estimators, const AnalysisOptions& base);

// Mean over walls of sqrt(lx ly) / r_max.
double mean_wall_length(const std::vector<WallForceField>& walls);

// Interval of e excludes v.
inline bool excludes(const ExponentEstimate& e, double v) { return v < e.ci_low || v > e.ci_high; }
// The two intervals share a point / lie apart. Both are false where either estimate has no
// interval (its bounds are NaN): neither "the same" nor "different" is shown then.
inline bool intervals_overlap(const ExponentEstimate& a, const ExponentEstimate& b) {
  return a.ci_low <= b.ci_high && b.ci_low <= a.ci_high;
}
inline bool intervals_apart(const ExponentEstimate& a, const ExponentEstimate& b) {
  return a.ci_high < b.ci_low || b.ci_high < a.ci_low;
}

// "-1.512 [-1.600, -1.430]", or "-1.512 (no interval)" (decimals: 3).
std::string format_estimate(const ExponentEstimate& e, int decimals = 3);
// The null test of `model` in the analysis, or null.
const NullTest* find_null_test(const CellAnalysis& a, const std::string& model);
// "0.030 (null -1.86 ± 0.19)" for s (n_delta) or t, "—" without that null.
std::string format_null_p(const CellAnalysis& a, const std::string& model, bool n_delta);

// CSV: label,estimator,r_max_cells,wall_length,r_max_over_l,centres,walls,n_delta,n_delta_low,
//      n_delta_high,sigma_r,sigma_r_low,sigma_r_high,error
std::string exponent_scan_csv(const std::vector<ExponentScanRow>& rows, bool header = true);
// CSV per radius: label,estimator,r_max_cells,r_star,cells,mean_n,mu_p,sigma_p,sigma_rel,delta_rel,
//      clt_sigma_rel,clt_delta_rel
std::string radius_scan_csv(const std::vector<ExponentScanRow>& rows, bool header = true);
// Markdown table with the exponents, their intervals and the p-values of every null test.
std::string exponent_scan_markdown(const std::vector<ExponentScanRow>& rows);

}  // namespace granforce
