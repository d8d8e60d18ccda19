#include "src/cell_design.h"

#include <algorithm>
#include <array>
#include <tuple>
#include <cmath>
#include <limits>

#include "src/errors.h"
#include "src/rng.h"
#include "src/sample_statistics.h"

namespace granforce {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Radius holding n contacts on average: log-log interpolation of <n>(R*), area scaling outside.
double radius_for(double n, const std::vector<RadiusStatistics>& r) {
  if (!(n > 0)) return 0;
  if (n <= r.front().mean_n) return r.front().r_star * std::sqrt(n / r.front().mean_n);
  if (n >= r.back().mean_n) return r.back().r_star * std::sqrt(n / r.back().mean_n);
  for (size_t k = 1; k < r.size(); ++k)
    if (r[k].mean_n >= n) {
      const double x0 = std::log(r[k - 1].mean_n), x1 = std::log(r[k].mean_n);
      const double y0 = std::log(r[k - 1].r_star), y1 = std::log(r[k].r_star);
      const double t = x1 > x0 ? (std::log(n) - x0) / (x1 - x0) : 0;
      return std::exp(y0 + t * (y1 - y0));
    }
  return r.back().r_star;
}

// Index of the smallest radius from which coverage stays >= confidence, or -1.
int direct_index(const std::vector<RadiusStatistics>& r, double confidence) {
  int k = static_cast<int>(r.size());
  while (k > 0 && r[static_cast<size_t>(k - 1)].coverage >= confidence) --k;
  return k == static_cast<int>(r.size()) ? -1 : k;
}

double power_law_n(const std::vector<RadiusStatistics>& r, double tolerance, double* slope) {
  const PowerLawFit f = n_delta_fit(r);
  if (slope) *slope = f.exponent;
  return f.prefactor * std::pow(tolerance, f.exponent);
}

std::pair<double, double> interval(std::vector<double> v) {
  if (v.empty()) return {std::nan(""), std::nan("")};
  return {quantile_inplace(v, 0.025), quantile_inplace(v, 0.975)};
}

}  // namespace

CellDesign design_cell(const std::vector<WallForceField>& walls, const DesignOptions& opt) {
  if (!(opt.tolerance > 0 && opt.tolerance < 1)) throw InputError("--tolerance must be in (0, 1)");
  if (!(opt.confidence > 0 && opt.confidence < 1)) throw InputError("--confidence must be in (0, 1)");
  const double alpha = 1 - opt.confidence;
  CellDesign d;
  double mean = 0, sigma = 0;
  long contacts = 0;
  pooled_force_moments(walls, mean, sigma, contacts);
  d.force_cv = sigma / mean;

  CellOptions copt = opt.cells;
  copt.seed = opt.seed;
  const CellSamples s = sample_pressure_cells(walls, copt);
  d.radii = radius_statistics(s, s.used, alpha, mean, sigma, true, opt.tolerance);
  const Resampling res = resampling_units(s, walls, copt.r_max);
  d.resampling = res.kind;
  d.units = res.units;
  const auto boot = res.units >= 2 ? bootstrap_statistics(s, res, alpha, opt.tolerance, opt.bootstrap, opt.seed)
                                   : std::vector<std::vector<RadiusStatistics>>{};
  d.resamples = static_cast<int>(boot.size());

  // Direct.
  d.direct.method = "direct: measured coverage of +-tolerance";
  const int k = direct_index(d.radii, opt.confidence);
  d.direct.found = k >= 0;
  if (d.direct.found) {
    d.direct.r_star = d.radii[static_cast<size_t>(k)].r_star;
    d.direct.n = d.radii[static_cast<size_t>(k)].mean_n;
  } else {
    d.direct.r_star = d.direct.n = kInf;
    d.direct.note = "no grid radius reaches the confidence: the cell must be larger than R*_max";
  }
  // Power law and CLT.
  d.power_law.method = "power law <n> = A (delta_alpha/mu_P)^s";
  d.power_law.n = power_law_n(d.radii, opt.tolerance, &d.exponent);
  d.power_law.r_star = radius_for(d.power_law.n, d.radii);
  const double z = normal_quantile(1 - alpha / 2);
  d.clt.method = "CLT, eq. (9)";
  d.clt.n = std::pow(z * d.force_cv / opt.tolerance, 2);
  d.clt.r_star = radius_for(d.clt.n, d.radii);
  if (d.power_law.r_star > d.radii.back().r_star)
    d.power_law.note = "extrapolated beyond R*_max by area scaling";
  if (d.clt.r_star > d.radii.back().r_star) d.clt.note = "extrapolated beyond R*_max by area scaling";

  // Intervals. The CLT's uncertainty is that of σ_w/<f> and of the n(R) map over the same units.
  std::vector<double> dr, dn, pn, pr, ps, cn, cr;
  for (size_t b = 0; b < boot.size(); ++b) {
    const auto& st = boot[b];
    const int kb = direct_index(st, opt.confidence);
    dr.push_back(kb >= 0 ? st[static_cast<size_t>(kb)].r_star : kInf);
    dn.push_back(kb >= 0 ? st[static_cast<size_t>(kb)].mean_n : kInf);
    try {
      double slope = 0;
      const double n = power_law_n(st, opt.tolerance, &slope);
      pn.push_back(n);
      pr.push_back(radius_for(n, st));
      ps.push_back(slope);
    } catch (const NumericalError&) {
    }
    cr.push_back(radius_for(d.clt.n, st));
  }
  auto set = [](DesignAnswer& a, std::vector<double> n, std::vector<double> r) {
    std::tie(a.n_low, a.n_high) = interval(std::move(n));
    std::tie(a.r_star_low, a.r_star_high) = interval(std::move(r));
  };
  set(d.direct, dn, dr);
  set(d.power_law, pn, pr);
  std::tie(d.exponent_low, d.exponent_high) = interval(ps);
  // CLT n: bootstrap of the force c.v. over the same units (walls, or blocks of contacts).
  {
    const double side = 2.0 * copt.r_max * walls[0].wall.r_max;
    std::vector<std::array<double, 3>> unit;  // n, Σf, Σf²
    if (walls.size() >= 2) {
      for (const auto& w : walls) unit.push_back({static_cast<double>(w.size()), w.forces.sum(), w.forces.squaredNorm()});
    } else {
      const auto& w = walls[0];
      const int nx = std::max(1, static_cast<int>(std::ceil(w.wall.lx / side)));
      const int ny = std::max(1, static_cast<int>(std::ceil(w.wall.ly / side)));
      unit.assign(static_cast<size_t>(nx * ny), {0, 0, 0});
      for (Eigen::Index i = 0; i < w.size(); ++i) {
        const int bx = std::min(nx - 1, static_cast<int>(w.positions(0, i) / side));
        const int by = std::min(ny - 1, static_cast<int>(w.positions(1, i) / side));
        auto& u = unit[static_cast<size_t>(by * nx + bx)];
        u[0] += 1;
        u[1] += w.forces[i];
        u[2] += w.forces[i] * w.forces[i];
      }
    }
    if (unit.size() >= 2) {
      for (int b = 0; b < opt.bootstrap; ++b) {
        Rng rng = make_stream(opt.seed, 0x636c74ULL + static_cast<std::uint64_t>(b));
        double n = 0, s1 = 0, s2 = 0;
        for (size_t i = 0; i < unit.size(); ++i) {
          const auto& u = unit[std::min(unit.size() - 1, static_cast<size_t>(uniform01(rng) * static_cast<double>(unit.size())))];
          n += u[0];
          s1 += u[1];
          s2 += u[2];
        }
        if (n < 2) continue;
        const double m = s1 / n, v = std::max(0.0, s2 / n - m * m);
        cn.push_back(std::pow(z * std::sqrt(v) / m / opt.tolerance, 2));
      }
    }
  }
  std::tie(d.clt.n_low, d.clt.n_high) = interval(cn);
  std::tie(d.clt.r_star_low, d.clt.r_star_high) = interval(cr);
  if (!cn.empty()) {
    // The radius interval combines the spread of n with that of the n(R) map.
    d.clt.r_star_low = std::min(d.clt.r_star_low, radius_for(d.clt.n_low, d.radii));
    d.clt.r_star_high = std::max(d.clt.r_star_high, radius_for(d.clt.n_high, d.radii));
  }
  return d;
}

}  // namespace granforce
