// The sensor-design answer: how large must a pressure cell be so that one reading lies within
// ±tolerance of the mean pressure μ_P with probability `confidence` (= 1 - α)?
//
// Three answers, side by side:
//   direct:    the smallest grid radius R* from which the measured fraction of cells with
//              |P_j - μ_P| <= tolerance μ_P stays >= confidence (no model at all). The preferred
//              answer: `answer` is the direct one whenever the grid reaches it;
//   power law: the measured law <n> = A (δ_α/μ_P)^s at α = 1 - confidence (src/cell_statistics.h:
//              ln δ on ln <n>, over the radii with <n> >= n_min), evaluated at δ = tolerance
//              (the paper's Fig. 7 read as a design rule);
//   CLT:       eq. (9), n = 2 (P_f/δ_α)² ierf²(1-α) = (Φ⁻¹(1-α/2) σ_w / (<f> tolerance))².
// A number of contacts n becomes a radius through the measured <n>(R*) (log-log interpolation on
// the grid, area scaling n ∝ R² beyond it).
// Intervals are the analyser's calibrated ones: K realisations of the interval model on the same
// positions (src/cell_statistics.h), each put through the same three answers; an answer's interval
// is the pivot [v - (q97.5 - median), v + (median - q2.5)] of the realisations, in log space (the
// answers are positive and skewed), infinite where realisations do not reach the confidence.
// A cell wider than max_wall_fraction of its wall's area is flagged: its reading is no longer a
// local one, and the wall's fixed total makes the coverage optimistic.
#pragma once

#include <string>
#include <vector>

#include "src/cell_statistics.h"

namespace granforce {

struct DesignOptions {
  double tolerance = 0.05;
  double confidence = 0.95;
  CellOptions cells;    // radius grid and estimator
  int bootstrap = 200;  // realisations of the interval model (0: no interval)
  double n_min = 5;     // power-law fit range
  double max_wall_fraction = 0.10;
  std::uint64_t seed = 1;
  ForceEnsembleFactory interval_model;  // empty: no interval
  bool progress = false;                // progress lines on stderr (long work)
  // Optional: keeps the interval model's realisations for a later call with the same model (the
  // factory must then return the same object), e.g. two tolerances on one set of walls. The
  // realisations, and so the bytes, are those a call without it draws (src/realisation_store.h).
  RealisationStore* realisations = nullptr;
};

struct DesignAnswer {
  std::string method;
  bool found = false;  // direct: reached within the grid
  double n = 0, n_low = 0, n_high = 0;
  double r_star = 0, r_star_low = 0, r_star_high = 0;  // infinite bounds: beyond the grid
  double wall_fraction = 0;                            // π R² / (mean wall area)
  std::string note;
};

struct CellDesign {
  DesignAnswer direct, power_law, clt;
  std::string answer;  // "direct" or "power_law" (the preferred one)
  double exponent = 0, exponent_low = kNoValue, exponent_high = kNoValue;  // s of the power law
  double force_cv = 0;                                                     // σ_w / <f>
  std::vector<RadiusStatistics> radii;                                     // with coverage
  long cells_used = 0;
  std::string interval_method;  // empty: no interval
  int realisations = 0;
  std::vector<std::string> warnings;
};

CellDesign design_cell(const std::vector<WallForceField>& walls, const DesignOptions& opt);

// Serialised forms, beside the types (src/cell_design_io.cc).
//   DesignAnswer: {method, n, n_low, n_high, r_star, r_star_low, r_star_high, wall_fraction, note}
//     (null = beyond the grid, or no interval)
//   CellDesign: answer, direct, power_law (with its exponent {value, ci_low, ci_high}), clt,
//     force_cv, interval_method (null without an interval), interval_realisations, cells_used,
//     warnings (no head, inputs or options: the caller adds those).
Json to_json(const DesignAnswer& d);
Json to_json(const CellDesign& d);
// design.csv of `granforce design-cell`: r_star,cells,mean_n,coverage,delta_rel, one row per radius.
std::string to_csv(const CellDesign& d);

}  // namespace granforce
