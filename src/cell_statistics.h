// Statistics of pressure-cell samples and the two power laws the paper reads from them.
//
// Per radius R over the estimator's cells: <n>, Var(n), μ_P, σ_P, δ_α (src/sample_statistics.h),
// δ_α/μ_P, and three references:
//   CLT (eq. 9):     σ_P/μ_P = (σ_w/<f>) / sqrt(<n>), δ_α/μ_P = Φ⁻¹(1-α/2) σ_P/μ_P for α > 0 and
//                    E[max of m normals] σ_P/μ_P for α = 0 (m cells), i.e. n = 2 (P_f/δ)² ierf²(1-α);
//   compound iid:    σ_P² = (<n> Var(f) + Var(n) <f>²) / (π R²)², the exact variance of a random
//                    sum of iid forces over a random number of contacts;
// with σ_w, <f> the pooled force moments of all contacts of all walls.
// Exponents: power laws <n> ∝ (δ_α/μ_P)^s (CLT: s = -2) and σ_P/μ_P ∝ R*^t (CLT: t = -1) over the
// radius grid, fitted by src/power_law.h (every replicate too). Their 95 % intervals come from a percentile
// bootstrap over walls (>= 2 walls: each resample draws whole walls, so the dependence of overlapping
// cells within a wall is kept) or, for a single wall, over square spatial blocks of side 2 R_max.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "src/power_law.h"
#include "src/pressure_cells.h"

namespace granforce {

struct RadiusStatistics {
  double r_star = 0;
  long cells = 0;
  double mean_n = 0, var_n = 0;
  double mu_p = 0, sigma_p = 0;
  double delta_alpha = 0;
  double delta_rel = 0;        // δ_α / μ_P
  double sigma_rel = 0;        // σ_P / μ_P
  double clt_sigma_rel = 0;    // CLT σ_P / μ_P
  double clt_delta_rel = 0;    // CLT δ_α / μ_P
  double compound_sigma_p = 0; // compound-iid σ_P
  double coverage = 0;         // fraction of cells with |P - μ_P| <= tolerance μ_P (if asked)
};

struct ExponentEstimate {
  double value = 0;
  double ci_low = 0, ci_high = 0;  // percentile bootstrap interval at `ci_level`
  double boot_stderr = 0;          // standard deviation of the bootstrap replicates
  // The least-squares interval of the same fit (Student t over the radius grid). It treats the
  // nested cells' points as independent, so it is too narrow; shown for comparison only.
  double lsq_stderr = 0, lsq_ci_low = 0, lsq_ci_high = 0;
};

struct AnalysisOptions {
  CellOptions cells;
  double alpha = 0;
  int bootstrap = 1000;      // resamples for the exponent intervals (0: no interval)
  double ci_level = 0.95;
  std::uint64_t seed = 1;    // bootstrap streams
};

struct CellAnalysis {
  std::vector<RadiusStatistics> radii;
  long centres = 0;          // eligible centres (paper estimator: cells at every R)
  long contacts = 0;         // all contacts of all walls
  long walls = 0;
  double force_mean = 0, force_sigma = 0;
  ExponentEstimate n_delta, sigma_r;
  std::string resampling;    // "walls" or "spatial blocks of one wall"
  long resampling_units = 0;
  int resamples = 0;
};

CellAnalysis analyse_pressure_cells(const std::vector<WallForceField>& walls, const AnalysisOptions& opt);

// Per-radius statistics of given samples; rows[k] lists the cells used at radius k (a bootstrap
// resample repeats rows). `references` adds the CLT and compound-iid columns; tolerance > 0 fills
// `coverage`.
std::vector<RadiusStatistics> radius_statistics(const CellSamples& s, const std::vector<std::vector<int>>& rows,
                                                double alpha, double force_mean, double force_sigma,
                                                bool references = true, double tolerance = 0);

// Pooled force moments <f>, σ_w over every contact of every wall.
void pooled_force_moments(const std::vector<WallForceField>& walls, double& mean, double& sigma, long& contacts);

// The bootstrap's resampling units: walls when there are several, else square blocks of side
// 2 R_max of the one wall.
struct Resampling {
  std::vector<int> unit;  // per centre
  long units = 0;
  std::string kind;
};
Resampling resampling_units(const CellSamples& s, const std::vector<WallForceField>& walls, double r_max_star);

// B resamples of the measured per-radius statistics (no reference columns); resample b draws the
// units from stream (seed, b), so the result is the same for any thread count.
std::vector<std::vector<RadiusStatistics>> bootstrap_statistics(const CellSamples& s, const Resampling& r,
                                                                double alpha, double tolerance, int resamples,
                                                                std::uint64_t seed);

// The two power laws from per-radius statistics (src/power_law.h); radii without a positive
// spread are left out. Throws NumericalError with fewer than three usable radii.
PowerLawFit n_delta_fit(const std::vector<RadiusStatistics>& r, double confidence = 0.95);
PowerLawFit sigma_r_fit(const std::vector<RadiusStatistics>& r, double confidence = 0.95);

}  // namespace granforce
