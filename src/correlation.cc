#include "src/correlation.h"

#include "src/resource_guard.h"

#include <algorithm>
#include <cmath>

#include "src/cell_grid.h"
#include "src/errors.h"

namespace granforce {

// Standard error: delta-method linearisation of the ratio C = N·A/(B·D) over centres
// (A = Σ f_i f_j, B = Σ f_i, D = Σ f_j, N = pairs, each a sum of per-centre parts). Centres whose
// neighbourhoods overlap are not independent, so this is a lower bound on the true error.
std::vector<CorrelationBin> correlation_function(const std::vector<WallForceField>& walls,
                                                 const CorrelationOptions& opt) {
  if (!(opt.corr_bin > 0)) throw InputError("--corr-bin must be > 0");
  if (!(opt.corr_max > opt.corr_bin)) throw InputError("--corr-max must exceed --corr-bin");
  const int bins = static_cast<int>(checked_count(std::floor(opt.corr_max / opt.corr_bin + 1e-9), 1e6,
                                                  "--corr-max / --corr-bin: the correlation function"));
  require_memory(static_cast<double>(bins) * 32 * static_cast<double>(walls.empty() ? 0 : walls[0].size()),
                 "--corr-bin: the correlation function's per-centre sums");
  struct Part {
    double a = 0, b = 0, d = 0, n = 0;
  };
  std::vector<std::vector<Part>> per_centre;  // [centre][bin]
  std::vector<Part> total(static_cast<size_t>(bins));
  for (const auto& w : walls) {
    const double unit = w.wall.r_max;
    const double reach = opt.corr_max * unit;
    CellGrid grid(w.positions, w.wall.lx, w.wall.ly, reach);
    for (Eigen::Index i = 0; i < w.size(); ++i) {
      const double x = w.positions(0, i), y = w.positions(1, i);
      const double edge = std::min({x, w.wall.lx - x, y, w.wall.ly - y});
      if (edge < opt.r_max_cells * unit) continue;
      std::vector<Part> parts(static_cast<size_t>(bins));
      const double fi = w.forces[i];
      grid.for_each_within(x, y, reach, [&](int j, double dist) {
        if (j == i) return;
        const int b = static_cast<int>(dist / unit / opt.corr_bin);
        if (b >= bins) return;
        Part& p = parts[static_cast<size_t>(b)];
        p.a += fi * w.forces[j];
        p.b += fi;
        p.d += w.forces[j];
        p.n += 1;
      });
      for (int b = 0; b < bins; ++b) {
        total[b].a += parts[b].a;
        total[b].b += parts[b].b;
        total[b].d += parts[b].d;
        total[b].n += parts[b].n;
      }
      per_centre.push_back(std::move(parts));
    }
  }
  if (per_centre.empty()) throw InputError("correlation function: no centre at distance >= R_max from the edges");
  std::vector<CorrelationBin> out;
  for (int b = 0; b < bins; ++b) {
    const Part& t = total[b];
    CorrelationBin cb;
    cb.r_star = (b + 0.5) * opt.corr_bin;
    cb.pairs = static_cast<long>(t.n);
    if (t.n == 0 || t.b == 0 || t.d == 0) {
      cb.c = std::nan("");
      cb.c_stderr = std::nan("");
    } else {
      cb.c = t.n * t.a / (t.b * t.d);
      double var = 0;
      for (const auto& pc : per_centre) {
        const Part& p = pc[b];
        const double psi = cb.c * (p.a / t.a + p.n / t.n - p.b / t.b - p.d / t.d);
        var += psi * psi;
      }
      cb.c_stderr = std::sqrt(var);
    }
    out.push_back(cb);
  }
  return out;
}

}  // namespace granforce
