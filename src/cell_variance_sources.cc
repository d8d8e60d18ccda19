#include "src/cell_variance_sources.h"

#include <cmath>
#include <string>

#include "src/errors.h"

namespace granforce {

CellVarianceSources::CellVarianceSources(const WallForceField& wall, const CellOptions& options)
    : layout_(make_cell_layout({wall}, options)) {}

std::vector<VarianceSources> CellVarianceSources::decompose(const Eigen::VectorXd& forces) const {
  if (forces.size() != layout_.wall_contacts.at(0))
    throw InputError("variance sources: " + std::to_string(forces.size()) + " forces for a wall of " +
                     std::to_string(layout_.wall_contacts.at(0)) + " contacts");
  const double mu = forces.mean();
  const Eigen::VectorXd at_mean = Eigen::VectorXd::Constant(forces.size(), mu);
  const Eigen::VectorXd g = forces.array() - mu;
  const Eigen::VectorXd g2 = g.array().square();
  // Fields 0..3: f, μ, g, g²; their cell "pressures" Σ/(π R²), folded per radius.
  const CellSums s = layout_.sweep({{&forces}, {&at_mean}, {&g}, {&g2}}, false);
  const double m = static_cast<double>(layout_.cells());
  std::vector<VarianceSources> out;
  for (int k = 0; k < s.radii; ++k) {
    auto mean = [&](int b) { return s.sum[s.at(b, k)] / m; };
    auto var = [&](int b) { return s.sum2[s.at(b, k)] / m - mean(b) * mean(b); };
    const double r = layout_.r_star[static_cast<size_t>(k)] * layout_.r_unit, area = M_PI * r * r;
    VarianceSources v;
    v.r_star = layout_.r_star[static_cast<size_t>(k)];
    v.cells = m;
    v.mean_count = layout_.count_sum[static_cast<size_t>(k)] / m;
    v.total = var(0);
    v.geometry = var(1);
    v.own = mean(3) / area;  // E[Σ g²] / (π R²)²: field 3's pressure carries one 1/(π R²)
    v.offset = mean(2) * mean(2);
    v.correlation = var(2) + v.offset - v.own;
    v.coupling = v.total - v.geometry - var(2);
    for (double x : {v.total, v.geometry, v.own, v.correlation, v.coupling})
      if (!std::isfinite(x))
        throw NumericalError("variance sources: a non-finite term at R* = " + std::to_string(v.r_star));
    out.push_back(v);
  }
  return out;
}

std::vector<VarianceSources> pool_variance_sources(const std::vector<std::vector<VarianceSources>>& walls) {
  if (walls.empty()) return {};
  std::vector<VarianceSources> out(walls.front().size());
  for (size_t k = 0; k < out.size(); ++k) {
    VarianceSources& p = out[k];
    p.r_star = walls.front()[k].r_star;
    double n = 0;
    for (const auto& w : walls) {
      if (w.size() != out.size() || std::abs(w[k].r_star - p.r_star) > 1e-12)
        throw InputError("variance sources: the walls' radius grids differ");
      const VarianceSources& v = w[k];
      p.cells += v.cells;
      n += v.cells * v.mean_count;
      p.total += v.cells * v.total;
      p.geometry += v.cells * v.geometry;
      p.own += v.cells * v.own;
      p.correlation += v.cells * v.correlation;
      p.coupling += v.cells * v.coupling;
      p.offset += v.cells * v.offset;
    }
    for (double* x : {&p.total, &p.geometry, &p.own, &p.correlation, &p.coupling, &p.offset}) *x /= p.cells;
    p.mean_count = n / p.cells;
  }
  return out;
}

}  // namespace granforce
