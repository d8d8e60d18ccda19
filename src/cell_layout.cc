#include "src/cell_layout.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "src/cell_grid.h"
#include "src/errors.h"
#include "src/rng.h"

namespace granforce {
namespace {

constexpr double kPi = 3.14159265358979323846;

double edge_distance(const WallForceField& w, Eigen::Index i) {
  if (w.wall.periodic) return 0.5 * std::min(w.wall.lx, w.wall.ly);  // no edges: half the period bounds R
  const double x = w.positions(0, i), y = w.positions(1, i);
  return std::min({x, w.wall.lx - x, y, w.wall.ly - y});
}

double squared_distance(const WallGeometry& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  double dx = a.x() - b.x(), dy = a.y() - b.y();
  if (g.periodic) {
    dx -= g.lx * std::round(dx / g.lx);
    dy -= g.ly * std::round(dy / g.ly);
  }
  return dx * dx + dy * dy;
}

// The nested independent set: greedy over a seeded random order (Fisher-Yates on our own stream,
// so the same seed gives the same cells everywhere), a centre accepted when it is >= 2 R_max from
// every accepted centre of its wall.
std::vector<int> independent_centres(const CellLayout& s, const std::vector<WallForceField>& walls, double r_max_star,
                                     std::uint64_t seed) {
  const int m = static_cast<int>(s.wall.size());
  std::vector<int> order(static_cast<size_t>(m));
  std::iota(order.begin(), order.end(), 0);
  Rng rng = make_stream(seed, 0x63656c6cULL);
  for (int i = m - 1; i > 0; --i) {
    const int j = static_cast<int>(uniform01(rng) * (i + 1));
    std::swap(order[i], order[std::min(j, i)]);
  }
  std::vector<std::vector<int>> per_wall(walls.size());
  std::vector<int> accepted;
  for (int c : order) {
    const auto& g = walls[s.wall[c]].wall;
    const double two_r = 2.0 * r_max_star * g.r_max;
    bool ok = true;
    for (int a : per_wall[s.wall[c]])
      if (squared_distance(g, s.centre.col(a), s.centre.col(c)) < two_r * two_r) {
        ok = false;
        break;
      }
    if (ok) {
      per_wall[s.wall[c]].push_back(c);
      accepted.push_back(c);
    }
  }
  std::sort(accepted.begin(), accepted.end());  // downstream sums run in one fixed order
  return accepted;
}

// Two contacts of one wall at the same point: a duplicated row or file, never a packing.
void require_distinct_contacts(const std::vector<WallForceField>& walls) {
  for (size_t w = 0; w < walls.size(); ++w) {
    const auto& p = walls[w].positions;
    std::vector<Eigen::Index> order(static_cast<size_t>(p.cols()));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
      return p(0, a) < p(0, b) || (p(0, a) == p(0, b) && p(1, a) < p(1, b));
    });
    for (size_t i = 1; i < order.size(); ++i)
      if (p(0, order[i]) == p(0, order[i - 1]) && p(1, order[i]) == p(1, order[i - 1])) {
        std::ostringstream m;
        m << "input " << w + 1 << ": contacts " << std::min(order[i], order[i - 1]) + 1 << " and "
          << std::max(order[i], order[i - 1]) + 1 << " coincide at (" << p(0, order[i]) << ", " << p(1, order[i])
          << "): a wall cannot hold two contacts at one point (duplicated rows?)";
        throw InputError(m.str());
      }
  }
}

}  // namespace

double largest_allowed_r_max(const std::vector<WallForceField>& walls) {
  double best = 0;
  for (const auto& w : walls)
    for (Eigen::Index i = 0; i < w.size(); ++i) best = std::max(best, edge_distance(w, i) / w.wall.r_max);
  return best;
}

CellLayout make_cell_layout(const std::vector<WallForceField>& walls, const CellOptions& opt) {
  if (walls.empty()) throw InputError("no wall force fields to analyse");
  CellLayout s;
  s.r_star = radius_grid(opt);
  s.r_unit = walls.front().wall.r_max;
  s.estimator = opt.cells;
  for (size_t w = 1; w < walls.size(); ++w) {
    if (std::abs(walls[w].wall.r_max - s.r_unit) > 1e-9 * s.r_unit) {
      std::ostringstream m;
      m << "input " << w + 1 << " has r_max = " << walls[w].wall.r_max << " but input 1 has r_max = " << s.r_unit
        << ": pooled walls must share r_max, the unit of R*";
      throw InputError(m.str());
    }
  }
  for (size_t w = 0; w < walls.size(); ++w) {
    const auto& g = walls[w].wall;
    if (g.periodic && opt.r_max * g.r_max > 0.5 * std::min(g.lx, g.ly) * (1 + 1e-12)) {
      std::ostringstream m;
      m << "--r-max " << opt.r_max << " exceeds half the period of periodic input " << w + 1 << " ("
        << 0.5 * std::min(g.lx, g.ly) / g.r_max << " r_max): a cell would overlap its own image";
      throw InputError(m.str());
    }
  }
  require_distinct_contacts(walls);
  // Centres.
  for (size_t w = 0; w < walls.size(); ++w) {
    const double reach = opt.r_max * walls[w].wall.r_max;
    s.wall_contacts.push_back(static_cast<long>(walls[w].size()));
    for (Eigen::Index i = 0; i < walls[w].size(); ++i)
      if (walls[w].wall.periodic || edge_distance(walls[w], i) >= reach) s.wall.push_back(static_cast<int>(w));
  }
  if (s.wall.empty()) {
    std::ostringstream m;
    m << "--r-max " << opt.r_max << " leaves no cell centre (every contact is closer than R_max to an "
      << "edge of its wall); the largest R_max these walls allow is " << largest_allowed_r_max(walls);
    throw InputError(m.str());
  }
  const auto m = static_cast<Eigen::Index>(s.wall.size());
  const auto k_count = static_cast<Eigen::Index>(s.r_star.size());
  s.centre.resize(2, m);
  std::vector<Eigen::Index> index(static_cast<size_t>(m));
  {
    Eigen::Index c = 0;
    for (size_t w = 0; w < walls.size(); ++w) {
      const double reach = opt.r_max * walls[w].wall.r_max;
      for (Eigen::Index i = 0; i < walls[w].size(); ++i)
        if (walls[w].wall.periodic || edge_distance(walls[w], i) >= reach) {
          s.centre.col(c) = walls[w].positions.col(i);
          index[static_cast<size_t>(c++)] = i;
        }
    }
  }
  // Neighbours within R_max, sorted by (distance, index): one pass per centre serves every radius.
  std::vector<CellGrid> grids;
  grids.reserve(walls.size());
  for (const auto& w : walls)
    grids.emplace_back(w.positions, w.wall.lx, w.wall.ly, w.wall.r_max * opt.r_max, w.wall.periodic);
  std::vector<std::vector<std::pair<double, int>>> lists(static_cast<size_t>(m));
  s.count.resize(m, k_count);
#pragma omp parallel for schedule(static)
  for (Eigen::Index c = 0; c < m; ++c) {
    auto& nb = lists[static_cast<size_t>(c)];
    const auto& w = walls[static_cast<size_t>(s.wall[c])];
    const double scale = w.wall.r_max;
    grids[static_cast<size_t>(s.wall[c])].for_each_within(s.centre(0, c), s.centre(1, c), opt.r_max * scale,
                                                          [&](int j, double d) { nb.emplace_back(d, j); });
    std::sort(nb.begin(), nb.end());
    for (Eigen::Index k = 0; k < k_count; ++k) {
      const double radius = s.r_star[static_cast<size_t>(k)] * scale;
      const auto end = std::upper_bound(nb.begin(), nb.end(), radius,
                                        [](double r, const auto& p) { return r < p.first; });
      s.count(c, k) = static_cast<double>(end - nb.begin());
    }
  }
  s.first.assign(static_cast<size_t>(m) + 1, 0);
  for (Eigen::Index c = 0; c < m; ++c)
    s.first[static_cast<size_t>(c) + 1] = s.first[static_cast<size_t>(c)] +
                                          static_cast<std::int64_t>(s.count(c, k_count - 1));
  s.neighbour.resize(static_cast<size_t>(s.first.back()));
  for (Eigen::Index c = 0; c < m; ++c) {
    const auto& nb = lists[static_cast<size_t>(c)];
    const auto n = static_cast<size_t>(s.count(c, k_count - 1));
    for (size_t j = 0; j < n; ++j) s.neighbour[static_cast<size_t>(s.first[static_cast<size_t>(c)]) + j] = nb[j].second;
  }
  if (opt.cells == CellEstimator::paper) {
    s.used.resize(static_cast<size_t>(m));
    std::iota(s.used.begin(), s.used.end(), 0);
  } else {
    s.used = independent_centres(s, walls, opt.r_max, opt.seed);
  }
  return s;
}

Eigen::MatrixXd CellLayout::pressures(const std::vector<const Eigen::VectorXd*>& forces) const {
  const auto m = static_cast<Eigen::Index>(wall.size());
  const auto k_count = static_cast<Eigen::Index>(r_star.size());
  Eigen::MatrixXd p(m, k_count);
  std::vector<double> area(r_star.size());
  for (size_t k = 0; k < r_star.size(); ++k) area[k] = kPi * std::pow(r_star[k] * r_unit, 2);
#pragma omp parallel for schedule(static)
  for (Eigen::Index c = 0; c < m; ++c) {
    const Eigen::VectorXd& f = *forces[static_cast<size_t>(wall[static_cast<size_t>(c)])];
    const int* nb = neighbour.data() + first[static_cast<size_t>(c)];
    double sum = 0;
    long taken = 0;
    for (Eigen::Index k = 0; k < k_count; ++k) {
      const auto n = static_cast<long>(count(c, k));
      for (; taken < n; ++taken) sum += f[nb[taken]];
      p(c, k) = sum / area[static_cast<size_t>(k)];
    }
  }
  return p;
}

Eigen::MatrixXd CellLayout::pressures(const std::vector<WallForceField>& walls) const {
  std::vector<const Eigen::VectorXd*> f;
  for (const auto& w : walls) f.push_back(&w.forces);
  return pressures(f);
}

}  // namespace granforce
