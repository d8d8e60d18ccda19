#include "src/cell_design.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "src/errors.h"
#include "src/rng.h"
#include "src/sample_statistics.h"
#include "src/text.h"

namespace granforce {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kDesignStreams = 0x64736e67ULL << 32;  // "dsng"

// Radius holding n contacts on average: log-log interpolation of <n>(R*), area scaling outside.
double radius_for(double n, const std::vector<RadiusStatistics>& r) {
  if (!(n > 0)) return 0;
  if (!std::isfinite(n)) return kInf;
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

// The three answers' numbers from one set of per-radius statistics.
struct Numbers {
  double direct_n = kInf, direct_r = kInf, power_n = kNoValue, power_r = kNoValue, exponent = kNoValue;
  double clt_n = kNoValue, clt_r = kNoValue;
};

Numbers numbers(const std::vector<RadiusStatistics>& r, const DesignOptions& opt, double force_cv) {
  Numbers x;
  const int k = direct_index(r, opt.confidence);
  if (k >= 0) {
    x.direct_r = r[static_cast<size_t>(k)].r_star;
    x.direct_n = r[static_cast<size_t>(k)].mean_n;
  }
  try {
    const PowerLawFit f = n_delta_fit(r, opt.n_min);
    x.exponent = f.exponent;
    x.power_n = f.prefactor * std::pow(opt.tolerance, f.exponent);
    x.power_r = radius_for(x.power_n, r);
  } catch (const NumericalError&) {
  }
  const double z = normal_quantile(1 - (1 - opt.confidence) / 2);
  x.clt_n = std::pow(z * force_cv / opt.tolerance, 2);
  x.clt_r = radius_for(x.clt_n, r);
  return x;
}

double force_cv_of(const std::vector<Eigen::VectorXd>& forces) {
  double n = 0, s1 = 0, s2 = 0;
  for (const auto& f : forces) {
    n += static_cast<double>(f.size());
    s1 += f.sum();
    s2 += f.squaredNorm();
  }
  const double m = s1 / n;
  return std::sqrt(std::max(0.0, s2 / n - m * m)) / m;
}

// The pivot interval in log space of a positive answer v from its realisations (NaN ignored,
// +inf kept: a realisation that never reaches the confidence).
std::pair<double, double> pivot(double v, std::vector<double> real) {
  real.erase(std::remove_if(real.begin(), real.end(), [](double x) { return std::isnan(x) || !(x > 0); }), real.end());
  if (real.size() < 20 || !(v > 0) || !std::isfinite(v)) return {kNoValue, kNoValue};
  std::vector<double> l;
  for (double x : real) l.push_back(std::log(x));
  std::sort(l.begin(), l.end());
  auto q = [&](double p) {
    const double pos = p * static_cast<double>(l.size() - 1);
    const auto i = static_cast<size_t>(pos);
    if (i + 1 >= l.size()) return l.back();
    if (!std::isfinite(l[i]) || !std::isfinite(l[i + 1])) return l[i + 1] > 0 ? kInf : l[i];
    return l[i] + (pos - static_cast<double>(i)) * (l[i + 1] - l[i]);
  };
  const double lo = q(0.025), med = q(0.5), hi = q(0.975), lv = std::log(v);
  if (!std::isfinite(med)) return {0, kInf};
  return {std::isfinite(hi) ? std::exp(lv - (hi - med)) : 0, std::exp(lv + (med - lo))};
}

}  // namespace

CellDesign design_cell(const std::vector<WallForceField>& walls, const DesignOptions& opt) {
  if (!(opt.tolerance > 0 && opt.tolerance < 1)) throw InputError("--tolerance must be in (0, 1)");
  if (!(opt.confidence > 0 && opt.confidence < 1)) throw InputError("--confidence must be in (0, 1)");
  if (opt.bootstrap != 0 && opt.bootstrap < kMinIntervalRealisations)
    throw InputError("--bootstrap " + std::to_string(opt.bootstrap) + ": an interval needs at least " +
                     std::to_string(kMinIntervalRealisations) + " realisations (0: no interval)");
  const double alpha = 1 - opt.confidence;
  CellDesign d;
  double mean = 0, sigma = 0;
  long contacts = 0;
  pooled_force_moments(walls, mean, sigma, contacts);
  d.force_cv = sigma / mean;

  CellOptions copt = opt.cells;
  copt.seed = opt.seed;
  const CellLayout layout = make_cell_layout(walls, copt);
  d.cells_used = static_cast<long>(layout.used.size());
  d.radii = radius_statistics(layout, walls, alpha, mean, sigma, true, opt.tolerance);
  const Numbers x = numbers(d.radii, opt, d.force_cv);

  d.direct.method = "direct: measured coverage of +-tolerance";
  d.direct.found = std::isfinite(x.direct_r);
  d.direct.r_star = x.direct_r;
  d.direct.n = x.direct_n;
  if (!d.direct.found) d.direct.note = "no grid radius reaches the confidence: the cell must be larger than R*_max";
  d.power_law.method = "power law <n> = A (delta_alpha/mu_P)^s";
  d.power_law.n = x.power_n;
  d.power_law.r_star = x.power_r;
  d.exponent = x.exponent;
  d.clt.method = "CLT, eq. (9)";
  d.clt.n = x.clt_n;
  d.clt.r_star = x.clt_r;
  if (d.power_law.r_star > d.radii.back().r_star) d.power_law.note = "extrapolated beyond R*_max by area scaling";
  if (d.clt.r_star > d.radii.back().r_star) d.clt.note = "extrapolated beyond R*_max by area scaling";
  d.answer = d.direct.found ? "direct" : "power_law";

  double area = 0;
  for (const auto& w : walls) area += w.wall.lx * w.wall.ly;
  area /= static_cast<double>(walls.size());
  for (DesignAnswer* a : {&d.direct, &d.power_law, &d.clt}) {
    a->wall_fraction = std::isfinite(a->r_star) ? kPi * std::pow(a->r_star * layout.r_unit, 2) / area : kInf;
    if (a->wall_fraction > opt.max_wall_fraction && std::isfinite(a->wall_fraction)) {
      const std::string flag = "the cell covers " + percent(a->wall_fraction, 0) + " of a wall (more than " +
                               percent(opt.max_wall_fraction, 0) + ")";
      a->note = a->note.empty() ? flag : a->note + "; " + flag;
    }
  }
  const DesignAnswer& chosen = d.direct.found ? d.direct : d.power_law;
  if (chosen.wall_fraction > opt.max_wall_fraction)
    d.warnings.push_back("the " + d.answer + " answer's cell covers " + percent(chosen.wall_fraction, 0) +
                         " of a wall: measure on larger walls (a periodic slab) before trusting it");

  if (opt.bootstrap == 0 || !opt.interval_model) return d;
  const auto model = opt.interval_model(walls);
  d.interval_method = "parametric bootstrap on the input's positions: " + model->description() + "; pivot in log space";
  std::vector<Numbers> real(static_cast<size_t>(opt.bootstrap));
  ProgressLine line("design-cell: interval realisations", opt.bootstrap, opt.progress);
  sweep_realisations(
      layout, *model, opt.bootstrap, opt.seed, kDesignStreams, true,
      [&](int k, const std::vector<Eigen::VectorXd>& forces, const CellSums& sums, int b) {
        const double cv = force_cv_of(forces);
        double m = 0;
        for (const auto& v : forces) m += v.sum();
        m /= static_cast<double>(contacts);
        const auto st = radius_statistics(layout, sums, b, alpha, m, cv * m, true, opt.tolerance);
        real[static_cast<size_t>(k)] = numbers(st, opt, cv);
      },
      &line, opt.realisations);
  d.realisations = opt.bootstrap;
  auto column = [&](double Numbers::*field) {
    std::vector<double> v;
    for (const auto& r : real) v.push_back(r.*field);
    return v;
  };
  std::tie(d.direct.n_low, d.direct.n_high) = pivot(d.direct.n, column(&Numbers::direct_n));
  std::tie(d.direct.r_star_low, d.direct.r_star_high) = pivot(d.direct.r_star, column(&Numbers::direct_r));
  std::tie(d.power_law.n_low, d.power_law.n_high) = pivot(d.power_law.n, column(&Numbers::power_n));
  std::tie(d.power_law.r_star_low, d.power_law.r_star_high) = pivot(d.power_law.r_star, column(&Numbers::power_r));
  std::tie(d.clt.n_low, d.clt.n_high) = pivot(d.clt.n, column(&Numbers::clt_n));
  std::tie(d.clt.r_star_low, d.clt.r_star_high) = pivot(d.clt.r_star, column(&Numbers::clt_r));
  {
    const bool direct = d.answer == "direct";
    const std::string w = interval_model_check("the " + d.answer + " answer's R*",
                                               (direct ? d.direct : d.power_law).r_star,
                                               column(direct ? &Numbers::direct_r : &Numbers::power_r));
    if (!w.empty()) d.warnings.push_back(w);
  }
  {
    std::vector<double> s;
    for (const auto& r : real)
      if (std::isfinite(r.exponent)) s.push_back(r.exponent);
    if (s.size() >= real.size() * 9 / 10 && s.size() > 1 && std::isfinite(d.exponent)) {
      double m = 0, m2 = 0;
      for (double v : s) m += v;
      m /= static_cast<double>(s.size());
      for (double v : s) m2 += (v - m) * (v - m);
      const double sd = std::sqrt(m2 / static_cast<double>(s.size() - 1));
      const double z = normal_quantile(0.975);
      d.exponent_low = d.exponent - z * sd;
      d.exponent_high = d.exponent + z * sd;
    }
  }
  return d;
}

}  // namespace granforce
