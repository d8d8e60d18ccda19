// Pressure cells on a wall (reference paper, §Theory and §Results).
//
// A cell is a disk of radius R centred on a wall contact; it holds the n contacts within R of the
// centre (the centre's own contact included) and reads P_j(R) = Σ f / (π R²). Centres are the
// contacts whose distance to every edge of their wall is at least R_max, so one set of centres
// serves every R <= R_max; a cell never spans two walls. Radii are R_k = r_min + k r_step (k = 0,
// 1, ...) up to r_max, in units of the wall's r_max (R* = R / r_max).
//
// Estimators (the estimator is part of the experiment; src/cell_layout.h has the details):
//   paper:       every eligible centre at every R, exactly as the paper; cells overlap, so the
//                samples at large R are strongly dependent.
//   independent: one nested set of m non-overlapping cells, chosen at R_max and used at every R.
//
// All radii come from one pass per centre (src/cell_layout.h): the contacts within R_max dropped
// into rings R_{k-1} < d <= R_k; n(R) and Σf(R) are then running sums over the rings up to each R.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "src/wall_force_field.h"

namespace granforce {

enum class CellEstimator { paper, independent };
CellEstimator parse_cell_estimator(const std::string& name);  // "paper" | "independent"
std::string to_string(CellEstimator e);

struct CellOptions {
  double r_min = 1.0;   // R*_min
  double r_max = 10.0;  // R*_max: also fixes the eligible centres
  double r_step = 0.25;
  CellEstimator cells = CellEstimator::paper;
  std::uint64_t seed = 1;  // order of the greedy non-overlapping selection (independent cells)
  // Paper estimator only: at most this many cells per wall, a seeded uniform subset of the wall's
  // eligible centres (0: every centre). Why: the sweep costs cells x <n(R_max)>, and a periodic
  // wall makes every contact a centre, so at a fixed R_max/L it grows as the square of the wall's
  // contacts (src/cell_layout.h). The interval model and the nulls read the same subset, and
  // tests/test_interval_coverage.cc measures the intervals' coverage with the cap binding.
  long max_cells_per_wall = 0;
};

// Radii R*_k of the grid; throws InputError on an empty or inverted range.
std::vector<double> radius_grid(const CellOptions& opt);

// Largest R*_max that leaves at least one centre on any of the walls.
double largest_allowed_r_max(const std::vector<WallForceField>& walls);

struct CellSamples {
  std::vector<double> r_star;  // K radii
  double r_unit = 1;           // the walls' common r_max: R = r_star * r_unit
  Eigen::MatrixXd pressure;    // m x K: P_j(R_k)
  Eigen::MatrixXd count;       // m x K: n_j(R_k)
  std::vector<int> wall;       // m: index of the centre's wall in the input
  Eigen::Matrix2Xd centre;     // m: centre positions (wall coordinates)
  // Per radius, the rows (centres) the estimator uses: all rows for `paper`, the same nested set of
  // non-overlapping cells at every radius for `independent`.
  std::vector<std::vector<int>> used;
  CellEstimator estimator = CellEstimator::paper;
};

// Throws InputError if the walls differ in r_max (R* would mean different lengths) or if R*_max
// leaves no centre (naming the largest R*_max the walls allow).

CellSamples sample_pressure_cells(const std::vector<WallForceField>& walls, const CellOptions& opt);

// The naive reference: a scan of every contact for every centre and every R. Same result as
// sample_pressure_cells with the paper estimator; kept for the test and the benchmark's baseline.
CellSamples sample_pressure_cells_naive(const std::vector<WallForceField>& walls, const CellOptions& opt);

}  // namespace granforce
