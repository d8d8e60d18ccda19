#include "src/pressure_cells.h"

#include <cmath>

#include "src/cell_layout.h"
#include "src/errors.h"

namespace granforce {
namespace {

constexpr double kPi = 3.14159265358979323846;

CellSamples from_layout(const CellLayout& l) {
  CellSamples s;
  s.r_star = l.r_star;
  s.r_unit = l.r_unit;
  s.wall = l.wall;
  s.centre = l.centre;
  s.used.assign(l.r_star.size(), l.used);
  s.estimator = l.estimator;
  return s;
}

}  // namespace

CellEstimator parse_cell_estimator(const std::string& name) {
  if (name == "paper") return CellEstimator::paper;
  if (name == "independent") return CellEstimator::independent;
  throw InputError("--cells: unknown estimator '" + name + "' (expected paper or independent)");
}

std::string to_string(CellEstimator e) { return e == CellEstimator::paper ? "paper" : "independent"; }

std::vector<double> radius_grid(const CellOptions& opt) {
  if (!(opt.r_min > 0)) throw InputError("--r-min: must be > 0");
  if (!(opt.r_step > 0)) throw InputError("--r-step: must be > 0");
  if (!(opt.r_max >= opt.r_min)) throw InputError("--r-max: must be >= --r-min");
  std::vector<double> r;
  // Index-based grid so that rounding never drops or adds the last radius.
  const long k_max = static_cast<long>(std::floor((opt.r_max - opt.r_min) / opt.r_step + 1e-9));
  for (long k = 0; k <= k_max; ++k) r.push_back(opt.r_min + static_cast<double>(k) * opt.r_step);
  return r;
}

CellSamples sample_pressure_cells(const std::vector<WallForceField>& walls, const CellOptions& opt) {
  const CellLayout layout = make_cell_layout(walls, opt);
  CellSamples s = from_layout(layout);
  std::vector<const Eigen::VectorXd*> f;
  for (const auto& w : walls) f.push_back(&w.forces);
  layout.matrices(f, s.pressure, s.count);
  return s;
}

CellSamples sample_pressure_cells_naive(const std::vector<WallForceField>& walls, const CellOptions& opt) {
  CellSamples s = from_layout(make_cell_layout(walls, opt));  // centres and the estimator's cells
  const auto m = static_cast<Eigen::Index>(s.wall.size());
  s.pressure.resize(m, static_cast<Eigen::Index>(s.r_star.size()));
  s.count.resize(m, static_cast<Eigen::Index>(s.r_star.size()));
  for (Eigen::Index c = 0; c < m; ++c) {
    const auto& w = walls[static_cast<size_t>(s.wall[static_cast<size_t>(c)])];
    for (size_t k = 0; k < s.r_star.size(); ++k) {
      const double radius = s.r_star[k] * w.wall.r_max;
      double sum = 0, n = 0;
      for (Eigen::Index j = 0; j < w.size(); ++j) {
        if (w.wall.separation(s.centre.col(c), w.positions.col(j)).norm() <= radius) {
          sum += w.forces[j];
          n += 1;
        }
      }
      s.count(c, static_cast<Eigen::Index>(k)) = n;
      s.pressure(c, static_cast<Eigen::Index>(k)) = sum / (kPi * radius * radius);
    }
  }
  return s;
}

}  // namespace granforce
