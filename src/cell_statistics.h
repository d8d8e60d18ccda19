// Statistics of pressure-cell samples, the two power laws the paper reads from them, their
// calibrated intervals and the same-position null tests (ARCHITECTURE.md, "Inference").
//
// Per radius R over the estimator's cells: <n>, Var(n), μ_P, σ_P, δ_α (src/sample_statistics.h),
// δ_α/μ_P, and references:
//   CLT (eq. 9):     σ_P/μ_P = (σ_w/<f>) / sqrt(<n>), δ_α/μ_P = Φ⁻¹(1-α/2) σ_P/μ_P for α > 0 and
//                    E[max of m normals] σ_P/μ_P for α = 0 (m cells), i.e. n = 2 (P_f/δ)² ierf²(1-α);
//   finite population: the CLT times sqrt((N - <n>)/(N - 1)), N the contacts of a wall: a cell that
//                    holds a fraction n/N of a wall whose total is fixed (local slope -N/(N-n));
//   compound iid:    σ_P² = (<n> Var(f) + Var(n) <f>²) / (π R²)², the exact variance of a random
//                    sum of iid forces over a random number of contacts;
// with σ_w, <f> the pooled force moments of all contacts of all walls.
//
// Exponents, over the radii whose <n> >= n_min (the fitted range starts where cells hold enough
// contacts for the sums to be near-Gaussian; the report says where):
//   s of <n> ∝ (δ_α/μ_P)^s: ln(δ_α/μ_P) regressed on ln<n>, s = 1/slope. Why this direction:
//     <n>(R) is a mean over many cells and nearly exact, while δ_α (a range or a quantile spread
//     of few cells) carries the noise; least squares of ln<n> on ln δ puts the noise in the
//     regressor and attenuates |s| (regression dilution, towards the paper's -1.5). Measured on
//     iid forces with independent cells: -1.81 the old way, -2.06 this way
//     (tests/test_interval_coverage.cc, 2000 repetitions).
//   t of σ_P/μ_P ∝ R*^t: ln(σ_P/μ_P) on ln R* (R* is exact).
// Both by src/power_law.h (least squares in log space).
//
// Intervals: a parametric bootstrap on the same positions. The interval model (a ForceEnsemble,
// normally the covariance-matched Gaussian-copula field with the walls' empirical marginals,
// models/null_ensembles.h) gives K realisations on exactly the input's positions, each analysed
// with the same estimator, grid and fit range; the interval is the pivot [θ̂ - (q97.5 - m*),
// θ̂ - (q2.5 - m*)], q and m* the quantiles and mean of the K realisations. For s = 1/b the pivot
// is taken on the slope b and mapped back (s = 1/b has no mean when b's law reaches 0: on a
// correlated GRF with independent cells its sd over realisations was 27); the interval then covers
// s* = 1/E[b̂], and it is (-inf, inf) when b's interval reaches 0. Why not the old percentile bootstrap over walls or
// blocks: six walls are six units and blocks of side 2 R_max on a 28-wide wall are four dependent
// ones, and a range statistic resampled by percentiles gives one-sided intervals (every resampled
// range is <= the original); its coverage was 78-90 %. The coverage of this method is measured in
// tests/test_interval_coverage.cc on the study set-ups (iid and correlated GRF forces, both
// estimators, six walls of L = 28.45 r_max).
//
// Null tests: K realisations of each null model on the same positions, the same estimator, grid,
// fit range and number of fields; two-sided rank p-values p = min(1, 2 min(1 + #{θ_k <= θ},
// 1 + #{θ_k >= θ}) / (K + 1)).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "src/cell_layout.h"
#include "src/force_ensemble.h"
#include "src/json_type.h"
#include "src/power_law.h"
#include "src/progress_line.h"
#include "src/pressure_cells.h"
#include "src/realisation_store.h"

namespace granforce {

// Fewer interval realisations than this cannot resolve a 95 % interval's width (the standard
// deviation of σ* is σ*/sqrt(2K): 7 % at K = 100); --bootstrap below it is refused.
constexpr int kMinIntervalRealisations = 100;
// Independent cells: fewer than this many cells in total is refused, fewer than kFewCells flagged.
constexpr long kMinIndependentCells = 10;
constexpr long kFewCells = 30;
// A cell at R*_max holding more than this fraction of a wall's contacts is flagged.
constexpr double kCoveredFractionFlag = 0.10;

struct RadiusStatistics {
  double r_star = 0;
  long cells = 0;
  double mean_n = 0, var_n = 0;
  double mu_p = 0, sigma_p = 0;
  double delta_alpha = 0;
  double delta_rel = 0;         // δ_α / μ_P
  double sigma_rel = 0;         // σ_P / μ_P
  double clt_sigma_rel = 0;     // CLT σ_P / μ_P
  double clt_delta_rel = 0;     // CLT δ_α / μ_P
  double fpc_sigma_rel = 0;     // CLT σ_P / μ_P with the finite-population factor
  double covered_fraction = 0;  // <n> / N (N: mean contacts per wall)
  double compound_sigma_p = 0;  // compound-iid σ_P
  double coverage = 0;          // fraction of cells with |P - μ_P| <= tolerance μ_P (if asked)
};

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

struct ExponentEstimate {
  double value = kNoValue;
  bool has_interval = false;
  double ci_low = kNoValue, ci_high = kNoValue;  // the pivot interval (NaN without an interval)
  double model_stderr = kNoValue;                // σ*: spread over the interval model's realisations
  std::string no_interval;                       // why there is none
  // The least-squares interval of the same fit (Student t over the radius grid). It treats the
  // nested cells' points as independent, so it is too narrow; shown for comparison only.
  double lsq_stderr = kNoValue, lsq_ci_low = kNoValue, lsq_ci_high = kNoValue;
};

struct NullStatistic {
  double observed = kNoValue, p_value = kNoValue, mean = kNoValue, sd = kNoValue;
};

struct NullTest {
  std::string model, description;
  int realisations = 0;  // that gave both exponents
  int failed = 0;        // realisations without three usable radii
  NullStatistic n_delta, sigma_r;
};

struct AnalysisOptions {
  CellOptions cells;
  double alpha = 0;
  double n_min = 5;     // fit radii with <n> >= n_min
  int bootstrap = 200;  // realisations of the interval model (0: no interval)
  double ci_level = 0.95;
  std::uint64_t seed = 1;                   // independent-cell order, interval and null streams
  ForceEnsembleFactory interval_model;      // empty: no interval
  std::vector<ForceEnsembleFactory> nulls;  // same-position null ensembles
  int ensemble = 99;                        // realisations per null
  bool progress = false;                    // progress lines on stderr (long work)
  // Keeps the interval and null realisations for the next analysis of the same walls with the
  // same models (exponent_scan); null: draw them here and drop them.
  RealisationStore* realisations = nullptr;
};

struct CellAnalysis {
  std::vector<RadiusStatistics> radii;
  long centres = 0;     // eligible centres
  long cells_used = 0;  // m: cells the estimator reads at every R
  long contacts = 0;    // all contacts of all walls
  long walls = 0;
  double force_mean = 0, force_sigma = 0;
  double n_min = 0, fit_start_r_star = 0;  // the fitted range starts at the first R* with <n> >= n_min
  int fit_points = 0;
  double covered_fraction = 0;  // <n>/N at R*_max
  ExponentEstimate n_delta, sigma_r;
  std::string interval_method;  // empty: no interval
  int interval_realisations = 0;
  std::vector<NullTest> null_tests;
  std::vector<std::string> warnings;  // flags a reader must see (few cells, covered fraction, ...)
};

CellAnalysis analyse_pressure_cells(const std::vector<WallForceField>& walls, const AnalysisOptions& opt);

// Per-radius statistics of field b of a sweep over the layout's used cells (the same at every
// radius). `references` adds the CLT, finite-population and compound-iid columns (wall_contacts: N
// per wall); tolerance > 0 fills `coverage`. alpha > 0 and tolerance > 0 need the sweep's values.
std::vector<RadiusStatistics> radius_statistics(const CellLayout& layout, const CellSums& sums, int b, double alpha,
                                                double force_mean, double force_sigma, bool references = true,
                                                double tolerance = 0);
// The same for one field on the layout (a sweep of its own).
std::vector<RadiusStatistics> radius_statistics(const CellLayout& layout, const std::vector<WallForceField>& walls,
                                                double alpha, double force_mean, double force_sigma,
                                                bool references = true, double tolerance = 0);

// Realisations 0 .. K-1 of `model` on the layout (stream stream_base + k of `seed`), swept a block
// at a time (kRealisationBlock fields per sweep: the grid walk is shared by the block). visit(k,
// forces, sums, b) is called once per realisation, concurrently for the realisations of a block
// (each writes only its own results); sums field b is realisation k. With a store, realisations
// are taken from it and kept in it (src/realisation_store.h): the same fields, drawn once.
constexpr int kRealisationBlock = 16;
using RealisationVisit =
    std::function<void(int k, const std::vector<Eigen::VectorXd>& forces, const CellSums& sums, int b)>;
void sweep_realisations(const CellLayout& layout, const ForceEnsemble& model, int realisations, std::uint64_t seed,
                        std::uint64_t stream_base, bool keep_values, const RealisationVisit& visit,
                        ProgressLine* progress = nullptr, RealisationStore* store = nullptr);
// The same for CellSamples, rows[k] the cells used at radius k (tests, benchmarks).
std::vector<RadiusStatistics> radius_statistics(const CellSamples& s, const std::vector<std::vector<int>>& rows,
                                                double alpha, double force_mean, double force_sigma,
                                                bool references = true, double tolerance = 0);

// Pooled force moments <f>, σ_w over every contact of every wall.
void pooled_force_moments(const std::vector<WallForceField>& walls, double& mean, double& sigma, long& contacts);

// The two power laws over the radii with <n> >= n_min (radii without a positive spread are left
// out). n_delta_fit returns the law <n> = A (δ_α/μ_P)^s from the regression of ln δ on ln <n>
// (exponent s = 1/slope, its least-squares error by the delta method). Throws NumericalError with
// fewer than three usable radii.
PowerLawFit n_delta_fit(const std::vector<RadiusStatistics>& r, double n_min, double confidence = 0.95);
PowerLawFit sigma_r_fit(const std::vector<RadiusStatistics>& r, double n_min, double confidence = 0.95);

// Exponents of K realisations of `model` on the layout (stream `stream_base + k` of `seed`, so the
// result is the same for any thread count); NaN where a realisation has no three usable radii.
struct EnsembleExponents {
  std::vector<double> n_delta, sigma_r;
  int failed = 0;
};
EnsembleExponents ensemble_exponents(const CellLayout& layout, const ForceEnsemble& model, int realisations,
                                     double alpha, double n_min, std::uint64_t seed, std::uint64_t stream_base,
                                     ProgressLine* progress = nullptr, RealisationStore* store = nullptr);

// Two-sided rank p-value of `observed` among the finite values of `ensemble`, with their mean and sd.
NullStatistic rank_test(double observed, const std::vector<double>& ensemble);

// The interval model's check: does it reproduce the observed statistic? An interval is the
// observed value with the spread of the model's realisations (a parametric bootstrap); where the
// observed value lies beyond nearly all of them (rank p < kModelCheckP), that spread is a world's
// the data are not in, and the interval is flagged. For a model that is right the flag appears with
// probability about kModelCheckP (2 %: at 200 realisations, at most one beyond the observed value;
// at the minimum of 100, none). Returns the warning, or "" when the model passes. `what` names the
// statistic ("the exponent s", "the direct answer's R*"); +inf realisations (a design answer that
// never reaches the confidence) count as beyond every finite value.
constexpr double kModelCheckP = 0.02;
std::string interval_model_check(const std::string& what, double observed, const std::vector<double>& realisations);

// Serialised forms, beside the types (src/cell_statistics_io.cc): the one serialiser of these
// results, which `granforce analyze`, design-cell, the studies and the Python module all use.
//   ExponentEstimate: {value, ci_low, ci_high (null without an interval), unbounded, model_stderr,
//     ci_level, no_interval, clt, least_squares {stderr, ci_low, ci_high, note}}
//   NullTest: {model, description, realisations, failed, n_delta {observed, p_value, mean, sd}, sigma_r}
//   CellAnalysis: n_delta_exponent, sigma_r_exponent, interval_method (null without an interval),
//     interval_realisations, fit {law, n_min, r_star_from, points}, cells {estimator, centres, used},
//     covered_fraction, warnings, null_tests, contacts, walls, force_mean, force_sigma, radii
//     (no head, inputs or options: the caller adds those).
Json to_json(const ExponentEstimate& e, double ci_level, double clt);
Json to_json(const NullTest& t);
Json to_json(const RadiusStatistics& r);
Json to_json(const CellAnalysis& a, const AnalysisOptions& opt);
// The per-radius table (cells.csv of `granforce analyze`): "# estimator", "# alpha" and "# seed"
// lines, a header, one row per radius at 10 significant digits; in_fit = 1 where <n> >= n_min.
std::string to_csv(const CellAnalysis& a, const AnalysisOptions& opt);

}  // namespace granforce
