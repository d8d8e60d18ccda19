#include "src/cell_layout.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>

#include "src/cell_grid.h"
#include "src/errors.h"
#include "src/resource_guard.h"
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
  return g.separation(b, a).squaredNorm();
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

// The paper estimator's cells under CellOptions::max_cells_per_wall: per wall, every centre when
// it has at most `cap`, else a uniform subset of `cap` drawn by a partial Fisher-Yates shuffle on
// the wall's own stream (so a wall's subset does not depend on the other walls). Sorted, as
// every `used` is.
std::vector<int> capped_paper_centres(const CellLayout& s, std::size_t walls, long cap, std::uint64_t seed) {
  std::vector<std::vector<int>> per_wall(walls);
  for (int c = 0; c < static_cast<int>(s.wall.size()); ++c) per_wall[static_cast<size_t>(s.wall[c])].push_back(c);
  std::vector<int> used;
  for (size_t w = 0; w < walls; ++w) {
    auto& v = per_wall[w];
    const auto k = static_cast<std::size_t>(cap);
    if (cap > 0 && v.size() > k) {
      Rng rng = make_stream(seed, 0x7375627365740000ULL | w);  // "subset", wall w
      for (std::size_t i = 0; i < k; ++i) {
        const std::size_t left = v.size() - i;
        const auto draw = static_cast<std::size_t>(uniform01(rng) * static_cast<double>(left));
        const std::size_t j = i + std::min(left - 1, draw);
        std::swap(v[i], v[j]);
      }
      v.resize(k);
    }
    used.insert(used.end(), v.begin(), v.end());
  }
  std::sort(used.begin(), used.end());
  return used;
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

// The rings of one wall in squared-distance space, so that no contact needs a square root: T_k is
// the largest double d² with sqrt(d²) <= R_k (square roots round monotonically, so
// sqrt(d²) <= R_k exactly when d² <= T_k: n_j(R_k) = #{d <= R_k} holds to the last bit), and a
// table over d² in Q steps gives the first candidate ring, corrected by a comparison or two.
struct Rings {
  std::vector<double> t;   // T_k
  std::vector<int> guess;  // per d² step: the smallest k with T_k >= the step's lower end
  double inv_step = 0;

  Rings(const std::vector<double>& r_star, double scale) {
    for (double r : r_star) {
      const double radius = r * scale;
      double x = radius * radius;
      while (std::sqrt(x) > radius) x = std::nextafter(x, 0.0);
      while (std::sqrt(std::nextafter(x, std::numeric_limits<double>::infinity())) <= radius)
        x = std::nextafter(x, std::numeric_limits<double>::infinity());
      t.push_back(x);
    }
    constexpr int kSteps = 4096;
    inv_step = kSteps / std::max(t.back(), 1e-300);
    guess.resize(kSteps);
    int k = 0;
    for (int q = 0; q < kSteps; ++q) {
      const double lo = q / inv_step;
      while (k < static_cast<int>(t.size()) && t[static_cast<size_t>(k)] < lo) ++k;
      guess[static_cast<size_t>(q)] = k;
    }
  }
  // The ring of squared distance d2: the smallest k with T_k >= d2 (K: beyond the grid).
  int of(double d2) const {
    const auto q = std::min(guess.size() - 1, static_cast<size_t>(d2 * inv_step));
    int k = guess[q];
    const int k_count = static_cast<int>(t.size());
    const double* tk = t.data();
    while (k < k_count && tk[k] < d2) ++k;
    return k;
  }
};

// The forces of B fields per wall, interleaved in grid-slot order: forces[w][slot * B + b].
std::vector<std::vector<double>> interleave(const CellLayout& l,
                                            const std::vector<std::vector<const Eigen::VectorXd*>>& fields) {
  const auto b_count = fields.size();
  std::vector<std::vector<double>> out(l.grids.size());
  double bytes = 0;
  for (const auto& g : l.grids) bytes += 8.0 * static_cast<double>(g->slots()) * static_cast<double>(b_count);
  require_memory(bytes, "the pressure cells' force fields (" + std::to_string(b_count) + " at a time)");
  for (size_t w = 0; w < l.grids.size(); ++w) {
    const CellGrid& g = *l.grids[w];
    auto& v = out[w];
    v.resize(static_cast<size_t>(g.slots()) * b_count);
    for (size_t b = 0; b < b_count; ++b) {
      const Eigen::VectorXd& f = *fields[b][w];
      if (f.size() != g.slots())
        throw InputError("a force field has " + std::to_string(f.size()) + " forces on wall " + std::to_string(w + 1) +
                         ", which has " + std::to_string(g.slots()) + " contacts");
    }
#pragma omp parallel for schedule(static)
    for (int s = 0; s < g.slots(); ++s)
      for (size_t b = 0; b < b_count; ++b) v[static_cast<size_t>(s) * b_count + b] = (*fields[b][w])[g.index(s)];
  }
  return out;
}

// r[b] += f[b] for the fields of one contact (r: its ring's sums; the two never alias). The
// realisation block's length is a constant the compiler vectorises.
inline void add_fields(double* __restrict r, const double* __restrict f, int b_count) {
  if (b_count == 16) {
    for (int b = 0; b < 16; ++b) r[b] += f[b];
  } else {
    for (int b = 0; b < b_count; ++b) r[b] += f[b];
  }
}

// Chunks of the sweep order: fixed by the number of cells alone, never by the thread count.
std::size_t chunk_size(std::size_t cells) { return std::clamp<std::size_t>(cells / 64, 16, 2048); }

// Visits the centres `order` (in chunks, in parallel) with B interleaved fields and calls
// sink(chunk, position, centre, n, p) per centre: n[k] = n_j(R_k), p[k * B + b] = P_j(R_k) of field b
// (the index of CellSums::at).
template <class Sink>
void sweep_centres(const CellLayout& l, const std::vector<int>& order, const std::vector<std::vector<double>>& forces,
                   int b_count, Sink&& sink) {
  const int k_count = static_cast<int>(l.r_star.size());
  std::vector<double> area(l.r_star.size());
  for (size_t k = 0; k < l.r_star.size(); ++k) area[k] = kPi * std::pow(l.r_star[k] * l.r_unit, 2);
  std::vector<Rings> rings;
  for (size_t w = 0; w < l.grids.size(); ++w) rings.emplace_back(l.r_star, l.wall_r_max[w]);
  const std::size_t chunk = chunk_size(order.size());
  const auto chunks = static_cast<long>((order.size() + chunk - 1) / chunk);
#pragma omp parallel
  {
    const auto kb = static_cast<size_t>(k_count) * static_cast<size_t>(b_count);
    std::vector<double> ring_f(kb), ring_n(static_cast<size_t>(k_count)), n(static_cast<size_t>(k_count)), p(kb),
        run(static_cast<size_t>(b_count));
#pragma omp for schedule(dynamic)
    for (long ch = 0; ch < chunks; ++ch) {
      const std::size_t end = std::min(order.size(), static_cast<std::size_t>(ch + 1) * chunk);
      for (std::size_t pos = static_cast<std::size_t>(ch) * chunk; pos < end; ++pos) {
        const int c = order[pos];
        const auto w = static_cast<size_t>(l.wall[static_cast<size_t>(c)]);
        const Rings& ring = rings[w];
        const double* f = b_count > 0 ? forces[w].data() : nullptr;
        std::fill(ring_f.begin(), ring_f.end(), 0.0);
        double* ring_sum = ring_f.data();
        std::fill(ring_n.begin(), ring_n.end(), 0.0);
        l.grids[w]->for_each_slot_within(l.centre(0, c), l.centre(1, c), l.r_max_star * l.wall_r_max[w],
                                         [&](int s, double d2) {
                                           const int k = ring.of(d2);
                                           if (k >= k_count) return;
                                           ring_n[static_cast<size_t>(k)] += 1;
                                           if (b_count == 0) return;
                                           add_fields(ring_sum + static_cast<std::ptrdiff_t>(k) * b_count,
                                                      f + static_cast<std::ptrdiff_t>(s) * b_count, b_count);
                                         });
        double count = 0;
        std::fill(run.begin(), run.end(), 0.0);
        for (int k = 0; k < k_count; ++k) {
          count += ring_n[static_cast<size_t>(k)];
          n[static_cast<size_t>(k)] = count;
          for (int b = 0; b < b_count; ++b) {
            run[static_cast<size_t>(b)] += ring_f[static_cast<size_t>(k) * b_count + b];
            p[static_cast<size_t>(k) * b_count + b] = run[static_cast<size_t>(b)] / area[static_cast<size_t>(k)];
          }
        }
        sink(static_cast<std::size_t>(ch), pos, c, n.data(), p.data());
      }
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
  if (opt.max_cells_per_wall < 0)
    throw InputError("--max-cells-per-wall " + std::to_string(opt.max_cells_per_wall) +
                     ": expected a number of cells >= 1, or 0 for every centre");
  CellLayout s;
  s.r_star = radius_grid(opt);
  s.r_unit = walls.front().wall.r_max;
  s.r_max_star = opt.r_max;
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
    s.wall_r_max.push_back(walls[w].wall.r_max);
    for (Eigen::Index i = 0; i < walls[w].size(); ++i)
      if (walls[w].wall.periodic || edge_distance(walls[w], i) >= reach) {
        s.wall.push_back(static_cast<int>(w));
        s.contact.push_back(static_cast<int>(i));
      }
  }
  if (s.wall.empty()) {
    std::ostringstream m;
    m << "--r-max " << opt.r_max << " leaves no cell centre (every contact is closer than R_max to an "
      << "edge of its wall); the largest R_max these walls allow is " << largest_allowed_r_max(walls);
    throw InputError(m.str());
  }
  const auto m = static_cast<Eigen::Index>(s.wall.size());
  s.centre.resize(2, m);
  for (Eigen::Index c = 0; c < m; ++c)
    s.centre.col(c) =
        walls[static_cast<size_t>(s.wall[static_cast<size_t>(c)])].positions.col(s.contact[static_cast<size_t>(c)]);
  // One grid per wall; buckets of R_max / 8 keep the chord clipping tight.
  std::vector<std::vector<int>> slot_of(walls.size());
  for (size_t w = 0; w < walls.size(); ++w) {
    const auto& g = walls[w].wall;
    s.grids.push_back(
        std::make_shared<const CellGrid>(walls[w].positions, g.lx, g.ly, opt.r_max * g.r_max / 8, g.periodic));
    slot_of[w].resize(static_cast<size_t>(walls[w].size()));
    for (int slot = 0; slot < s.grids.back()->slots(); ++slot)
      slot_of[w][static_cast<size_t>(s.grids.back()->index(slot))] = slot;
  }
  if (opt.cells == CellEstimator::paper) {
    s.used = capped_paper_centres(s, walls.size(), opt.max_cells_per_wall, opt.seed);
  } else {
    s.used = independent_centres(s, walls, opt.r_max, opt.seed);
  }
  s.sweep_order = s.used;
  std::sort(s.sweep_order.begin(), s.sweep_order.end(), [&](int a, int b) {
    const int wa = s.wall[static_cast<size_t>(a)], wb = s.wall[static_cast<size_t>(b)];
    if (wa != wb) return wa < wb;
    return slot_of[static_cast<size_t>(wa)][static_cast<size_t>(s.contact[static_cast<size_t>(a)])] <
           slot_of[static_cast<size_t>(wb)][static_cast<size_t>(s.contact[static_cast<size_t>(b)])];
  });
  // Σ n and Σ n² per radius: integers, exact in doubles (below 2^53) in any order.
  const auto k_count = s.r_star.size();
  const std::size_t chunks =
      (s.sweep_order.size() + chunk_size(s.sweep_order.size()) - 1) / chunk_size(s.sweep_order.size());
  std::vector<double> sums(chunks * k_count * 2, 0.0);
  sweep_centres(s, s.sweep_order, {}, 0, [&](std::size_t ch, std::size_t, int, const double* n, const double*) {
    double* a = sums.data() + ch * k_count * 2;
    for (size_t k = 0; k < k_count; ++k) {
      a[k] += n[k];
      a[k_count + k] += n[k] * n[k];
    }
  });
  s.count_sum.assign(k_count, 0.0);
  s.count_sum2.assign(k_count, 0.0);
  for (std::size_t ch = 0; ch < chunks; ++ch)
    for (size_t k = 0; k < k_count; ++k) {
      s.count_sum[k] += sums[ch * k_count * 2 + k];
      s.count_sum2[k] += sums[ch * k_count * 2 + k_count + k];
    }
  return s;
}

CellSums CellLayout::sweep(const std::vector<std::vector<const Eigen::VectorXd*>>& fields, bool keep_values) const {
  CellSums out;
  out.fields = static_cast<int>(fields.size());
  out.radii = static_cast<int>(r_star.size());
  const auto kb = static_cast<size_t>(out.fields) * static_cast<size_t>(out.radii);
  const std::size_t cells = sweep_order.size();
  if (keep_values) {
    require_memory(8.0 * static_cast<double>(kb) * static_cast<double>(cells),
                   "every cell's pressure at every radius (for the quantiles of --alpha > 0 or a coverage)");
    out.values.assign(kb, std::vector<double>(cells));
  }
  const auto forces = interleave(*this, fields);
  const std::size_t chunk = chunk_size(cells);
  const std::size_t chunks = (cells + chunk - 1) / chunk;
  // Per chunk: Σ P, Σ P², min, max of each (field, radius), folded below in chunk order.
  std::vector<double> acc(chunks * kb * 4);
  for (std::size_t ch = 0; ch < chunks; ++ch)
    for (size_t i = 0; i < kb; ++i) {
      acc[(ch * 4 + 2) * kb + i] = std::numeric_limits<double>::infinity();
      acc[(ch * 4 + 3) * kb + i] = -std::numeric_limits<double>::infinity();
    }
  sweep_centres(*this, sweep_order, forces, out.fields,
                [&](std::size_t ch, std::size_t pos, int, const double*, const double* p) {
                  double* s1 = acc.data() + ch * 4 * kb;
                  double* s2 = s1 + kb;
                  double* lo = s2 + kb;
                  double* hi = lo + kb;
                  for (size_t i = 0; i < kb; ++i) {
                    s1[i] += p[i];
                    s2[i] += p[i] * p[i];
                    lo[i] = std::min(lo[i], p[i]);
                    hi[i] = std::max(hi[i], p[i]);
                  }
                  if (keep_values)
                    for (size_t i = 0; i < kb; ++i) out.values[i][pos] = p[i];
                });
  out.sum.assign(kb, 0.0);
  out.sum2.assign(kb, 0.0);
  out.min.assign(kb, std::numeric_limits<double>::infinity());
  out.max.assign(kb, -std::numeric_limits<double>::infinity());
  for (std::size_t ch = 0; ch < chunks; ++ch)
    for (size_t i = 0; i < kb; ++i) {
      out.sum[i] += acc[(ch * 4) * kb + i];
      out.sum2[i] += acc[(ch * 4 + 1) * kb + i];
      out.min[i] = std::min(out.min[i], acc[(ch * 4 + 2) * kb + i]);
      out.max[i] = std::max(out.max[i], acc[(ch * 4 + 3) * kb + i]);
    }
  return out;
}

void CellLayout::matrices(const std::vector<const Eigen::VectorXd*>& forces, Eigen::MatrixXd& pressure,
                          Eigen::MatrixXd& count) const {
  const auto m = static_cast<Eigen::Index>(wall.size());
  const auto k_count = static_cast<Eigen::Index>(r_star.size());
  require_memory(16.0 * static_cast<double>(m) * static_cast<double>(k_count), "every centre's pressures and counts");
  pressure.resize(m, k_count);
  count.resize(m, k_count);
  std::vector<int> all(static_cast<size_t>(m));
  std::iota(all.begin(), all.end(), 0);
  const auto interleaved = interleave(*this, {forces});
  sweep_centres(*this, all, interleaved, 1, [&](std::size_t, std::size_t, int c, const double* n, const double* p) {
    for (Eigen::Index k = 0; k < k_count; ++k) {
      count(c, k) = n[k];
      pressure(c, k) = p[k];
    }
  });
}

}  // namespace granforce
