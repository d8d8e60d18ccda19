// Where a pressure cell's variance comes from: the geometry of the contacts, each force's own
// fluctuation, the correlation of forces, or the coupling of forces to the contact geometry.
//
// On one wall with mean force μ and g_i = f_i - μ, a cell's sum S = Σ_{i in cell} f_i = μ n + G
// (n contacts, G = Σ g_i), and over the estimator's cells at one radius the variance of S splits
// exactly into
//   var(S) = var(μ n)                geometry:    the contact count's spread, every force at the mean
//          + E[Σ_i g_i²]             own:         each contact's own fluctuation
//          + E[Σ_{i != j} g_i g_j]   correlation: pairs of forces in one cell
//          + 2 cov(μ n, G)           coupling:    forces tied to the local contact count (load
//                                                 sharing: where more contacts share, each carries less)
//          - (E G)²                  offset:      0 when every contact is a centre and cells are all alike
// (moments over cells, divided by (π R²)² to read in pressure² like σ_P²). Forces that are iid
// given the positions have correlation and coupling 0 in expectation, so geometry + own is the
// "iid" variance; a shuffle of the wall's own forces keeps its total, which gives the correlation
// term -s² E[n (n - 1)] / (N - 1) (s² the forces' variance, N the wall's contacts): small while
// cells are a small part of the wall. Any model that draws forces on the same positions but
// independently of them (shuffle, iid, the Gaussian copula of the intervals) has coupling 0 in
// expectation and var(G) >= 0, so var(μ n) is a floor for it: a wall below that floor holds forces
// coupled to its geometry, which no such model reproduces (studies/h10_variance_sources.cc).
//
// Why per wall: walls of one packing carry different loads (a cube's x, y and z walls), so μ is
// the wall's own, and pooled figures are the cell-weighted means of the walls' terms.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "src/cell_layout.h"
#include "src/pressure_cells.h"
#include "src/wall_force_field.h"

namespace granforce {

// One radius on one wall (or pooled): the terms above, in pressure² units, and the cells behind them.
struct VarianceSources {
  double r_star = 0;
  double cells = 0;       // cells read (paper cells overlap: far fewer independent units)
  double mean_count = 0;  // <n>
  double total = 0;       // var(S) / (π R²)², the σ_P² of the wall's own forces about their mean
  double geometry = 0, own = 0, correlation = 0, coupling = 0, offset = 0;
  double iid() const { return geometry + own; }
};

// The cells of one wall, laid out once; decompose() then takes any forces on its contacts (the
// wall's own, or a null model's realisation on the same positions).
class CellVarianceSources {
 public:
  // InputError (from make_cell_layout) when R*_max leaves no centre or exceeds half a period.
  CellVarianceSources(const WallForceField& wall, const CellOptions& options);
  // Per radius of the grid. InputError if the forces are not one per contact; NumericalError if a
  // term is not finite.
  std::vector<VarianceSources> decompose(const Eigen::VectorXd& forces) const;

 private:
  CellLayout layout_;
};

// Cell-weighted mean of several walls' terms, radius by radius (the walls' grids must agree).
std::vector<VarianceSources> pool_variance_sources(const std::vector<std::vector<VarianceSources>>& walls);

}  // namespace granforce
