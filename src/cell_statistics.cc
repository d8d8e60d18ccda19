#include "src/cell_statistics.h"

#include "src/power_law.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "src/errors.h"
#include "src/rng.h"
#include "src/sample_statistics.h"

namespace granforce {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Sums, min and max of one unit's cells at one radius: for alpha = 0 and no tolerance every
// statistic is one of these, so a resample combines summaries in O(units) per radius.
struct Summary {
  double cells = 0, sn = 0, sp = 0, sp2 = 0;
  double pmin = std::numeric_limits<double>::infinity(), pmax = -std::numeric_limits<double>::infinity();
  void add(const Summary& m) {
    cells += m.cells;
    sn += m.sn;
    sp += m.sp;
    sp2 += m.sp2;
    pmin = std::min(pmin, m.pmin);
    pmax = std::max(pmax, m.pmax);
  }
};

void fill_interval(ExponentEstimate& e, std::vector<double> v, double level) {
  double m = 0, m2 = 0;
  for (double x : v) {
    m += x;
    m2 += x * x;
  }
  m /= static_cast<double>(v.size());
  e.boot_stderr = std::sqrt(std::max(0.0, m2 / static_cast<double>(v.size()) - m * m));
  const double tail = (1.0 - level) / 2;
  e.ci_low = quantile_inplace(v, tail);
  e.ci_high = quantile_inplace(v, 1.0 - tail);
}

}  // namespace

void pooled_force_moments(const std::vector<WallForceField>& walls, double& mean, double& sigma, long& contacts) {
  double sf = 0, sf2 = 0;
  contacts = 0;
  for (const auto& w : walls) {
    contacts += w.size();
    sf += w.forces.sum();
    sf2 += w.forces.squaredNorm();
  }
  const double n = static_cast<double>(std::max(1L, contacts));
  mean = sf / n;
  sigma = std::sqrt(std::max(0.0, sf2 / n - mean * mean));
}

Resampling resampling_units(const CellSamples& s, const std::vector<WallForceField>& walls, double r_max_star) {
  Resampling r;
  r.unit.resize(s.wall.size());
  if (walls.size() >= 2) {
    r.kind = "walls";
    r.units = static_cast<long>(walls.size());
    for (size_t c = 0; c < r.unit.size(); ++c) r.unit[c] = s.wall[c];
    return r;
  }
  r.kind = "spatial blocks of one wall";
  const double side = 2.0 * r_max_star * walls[0].wall.r_max;
  const int nx = std::max(1, static_cast<int>(std::ceil(walls[0].wall.lx / side)));
  std::map<int, int> dense;
  for (size_t c = 0; c < r.unit.size(); ++c) {
    const int bx = static_cast<int>(s.centre(0, static_cast<Eigen::Index>(c)) / side);
    const int by = static_cast<int>(s.centre(1, static_cast<Eigen::Index>(c)) / side);
    r.unit[c] = dense.emplace(by * nx + bx, static_cast<int>(dense.size())).first->second;
  }
  r.units = static_cast<long>(dense.size());
  return r;
}

std::vector<RadiusStatistics> radius_statistics(const CellSamples& s, const std::vector<std::vector<int>>& rows,
                                                double alpha, double force_mean, double force_sigma,
                                                bool references, double tolerance) {
  std::vector<RadiusStatistics> out(s.r_star.size());
  std::vector<double> values;
  for (size_t k = 0; k < s.r_star.size(); ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    RadiusStatistics& r = out[k];
    r.r_star = s.r_star[k];
    const auto& used = rows[k];
    r.cells = static_cast<long>(used.size());
    if (used.empty()) continue;
    double sn = 0, sn2 = 0, sp = 0, sp2 = 0;
    values.clear();
    for (int c : used) {
      const double n = s.count(c, kk), p = s.pressure(c, kk);
      sn += n;
      sn2 += n * n;
      sp += p;
      sp2 += p * p;
      values.push_back(p);
    }
    const double m = static_cast<double>(used.size());
    r.mean_n = sn / m;
    r.var_n = std::max(0.0, sn2 / m - r.mean_n * r.mean_n);
    r.mu_p = sp / m;
    r.sigma_p = std::sqrt(std::max(0.0, sp2 / m - r.mu_p * r.mu_p));  // population σ, as the paper
    if (tolerance > 0) {
      long inside = 0;
      for (double p : values) inside += std::abs(p - r.mu_p) <= tolerance * r.mu_p;
      r.coverage = static_cast<double>(inside) / m;
    }
    r.delta_alpha = central_half_width(values, alpha);
    r.delta_rel = r.mu_p > 0 ? r.delta_alpha / r.mu_p : 0;
    r.sigma_rel = r.mu_p > 0 ? r.sigma_p / r.mu_p : 0;
    if (!references) continue;
    const double cv = force_mean > 0 ? force_sigma / force_mean : 0;
    r.clt_sigma_rel = r.mean_n > 0 ? cv / std::sqrt(r.mean_n) : 0;
    const double z = alpha > 0 ? normal_quantile(1.0 - alpha / 2) : expected_normal_maximum(r.cells);
    r.clt_delta_rel = z * r.clt_sigma_rel;
    const double radius = r.r_star * s.r_unit;
    r.compound_sigma_p =
        std::sqrt(r.mean_n * force_sigma * force_sigma + r.var_n * force_mean * force_mean) / (kPi * radius * radius);
  }
  return out;
}

namespace {

// The points of the two power laws: (δ_α/μ_P, <n>) and (R*, σ_P/μ_P), radii without spread left out.
struct PowerLawPoints {
  std::vector<double> x, y;
};

PowerLawPoints n_delta_points(const std::vector<RadiusStatistics>& r) {
  PowerLawPoints p;
  for (const auto& s : r)
    if (s.delta_rel > 0 && s.mean_n > 0) {
      p.x.push_back(s.delta_rel);
      p.y.push_back(s.mean_n);
    }
  return p;
}

PowerLawPoints sigma_r_points(const std::vector<RadiusStatistics>& r) {
  PowerLawPoints p;
  for (const auto& s : r)
    if (s.sigma_rel > 0) {
      p.x.push_back(s.r_star);
      p.y.push_back(s.sigma_rel);
    }
  return p;
}

}  // namespace

PowerLawFit n_delta_fit(const std::vector<RadiusStatistics>& r, double confidence) {
  const PowerLawPoints p = n_delta_points(r);
  if (p.x.size() < 3) throw NumericalError("n(δ) exponent: fewer than three radii with δ_α > 0");
  return fit_power_law(p.x, p.y, {}, confidence);
}

PowerLawFit sigma_r_fit(const std::vector<RadiusStatistics>& r, double confidence) {
  const PowerLawPoints p = sigma_r_points(r);
  if (p.x.size() < 3) throw NumericalError("σ(R) exponent: fewer than three radii with σ_P > 0");
  return fit_power_law(p.x, p.y, {}, confidence);
}

std::vector<std::vector<RadiusStatistics>> bootstrap_statistics(const CellSamples& s, const Resampling& res,
                                                                double alpha, double tolerance, int resamples,
                                                                std::uint64_t seed) {
  const size_t k_count = s.r_star.size();
  const auto units = static_cast<size_t>(res.units);
  std::vector<std::vector<std::vector<int>>> by_unit(k_count, std::vector<std::vector<int>>(units));
  for (size_t k = 0; k < k_count; ++k)
    for (int c : s.used[k]) by_unit[k][static_cast<size_t>(res.unit[c])].push_back(c);
  const bool summaries = alpha <= 0 && tolerance <= 0;
  std::vector<std::vector<Summary>> summary;
  if (summaries) {
    summary.assign(k_count, std::vector<Summary>(units));
    for (size_t k = 0; k < k_count; ++k)
      for (size_t u = 0; u < units; ++u)
        for (int c : by_unit[k][u]) {
          const double p = s.pressure(c, static_cast<Eigen::Index>(k));
          Summary one;
          one.cells = 1;
          one.sn = s.count(c, static_cast<Eigen::Index>(k));
          one.sp = p;
          one.sp2 = p * p;
          one.pmin = one.pmax = p;
          summary[k][u].add(one);
        }
  }
  std::vector<std::vector<RadiusStatistics>> out(static_cast<size_t>(std::max(0, resamples)));
#pragma omp parallel for schedule(static)
  for (int b = 0; b < resamples; ++b) {
    Rng rng = make_stream(seed, 0x626f6f74ULL + static_cast<std::uint64_t>(b));
    std::vector<size_t> draw(units);
    for (auto& d : draw) d = std::min(static_cast<size_t>(uniform01(rng) * static_cast<double>(units)), units - 1);
    if (!summaries) {
      std::vector<std::vector<int>> rows(k_count);
      for (size_t k = 0; k < k_count; ++k)
        for (size_t d : draw) rows[k].insert(rows[k].end(), by_unit[k][d].begin(), by_unit[k][d].end());
      out[b] = radius_statistics(s, rows, alpha, 0, 0, false, tolerance);
      continue;
    }
    auto& st = out[b];
    st.resize(k_count);
    for (size_t k = 0; k < k_count; ++k) {
      Summary t;
      for (size_t d : draw) t.add(summary[k][d]);
      RadiusStatistics& r = st[k];
      r.r_star = s.r_star[k];
      r.cells = static_cast<long>(t.cells);
      if (t.cells == 0) continue;
      r.mean_n = t.sn / t.cells;
      r.mu_p = t.sp / t.cells;
      r.sigma_p = std::sqrt(std::max(0.0, t.sp2 / t.cells - r.mu_p * r.mu_p));
      r.delta_alpha = 0.5 * (t.pmax - t.pmin);
      r.delta_rel = r.mu_p > 0 ? r.delta_alpha / r.mu_p : 0;
      r.sigma_rel = r.mu_p > 0 ? r.sigma_p / r.mu_p : 0;
    }
  }
  return out;
}

CellAnalysis analyse_pressure_cells(const std::vector<WallForceField>& walls, const AnalysisOptions& opt) {
  if (walls.empty()) throw InputError("no wall force fields to analyse");
  if (!(opt.alpha >= 0 && opt.alpha < 1)) throw InputError("--alpha must be in [0, 1)");
  CellAnalysis a;
  a.walls = static_cast<long>(walls.size());
  pooled_force_moments(walls, a.force_mean, a.force_sigma, a.contacts);

  CellOptions copt = opt.cells;
  copt.seed = opt.seed;
  const CellSamples s = sample_pressure_cells(walls, copt);
  a.centres = static_cast<long>(s.pressure.rows());
  a.radii = radius_statistics(s, s.used, opt.alpha, a.force_mean, a.force_sigma);
  for (const auto& r : a.radii)
    if (r.cells < 2)
      throw NumericalError("R* = " + std::to_string(r.r_star) + " has fewer than two cells: no spread to measure");
  const PowerLawFit nd_fit = n_delta_fit(a.radii, opt.ci_level), sr_fit = sigma_r_fit(a.radii, opt.ci_level);
  auto set_fit = [](ExponentEstimate& e, const PowerLawFit& f) {
    e.value = f.exponent;
    e.lsq_stderr = f.exponent_stderr;
    e.lsq_ci_low = f.ci_low;
    e.lsq_ci_high = f.ci_high;
  };
  set_fit(a.n_delta, nd_fit);
  set_fit(a.sigma_r, sr_fit);

  const Resampling res = resampling_units(s, walls, opt.cells.r_max);
  a.resampling = res.kind;
  a.resampling_units = res.units;
  if (opt.bootstrap <= 0 || res.units < 2) {
    a.resamples = 0;
    a.n_delta.ci_low = a.n_delta.ci_high = a.n_delta.value;
    a.sigma_r.ci_low = a.sigma_r.ci_high = a.sigma_r.value;
    return a;
  }
  const auto boot = bootstrap_statistics(s, res, opt.alpha, 0, opt.bootstrap, opt.seed);
  std::vector<double> nd, sr;
  for (const auto& st : boot) {
    try {
      const double x = n_delta_fit(st).exponent, y = sigma_r_fit(st).exponent;
      nd.push_back(x);
      sr.push_back(y);
    } catch (const NumericalError&) {  // a resample without three usable radii
    }
  }
  if (nd.size() < boot.size() / 2)
    throw NumericalError("bootstrap: more than half of the resamples left no usable radius");
  fill_interval(a.n_delta, nd, opt.ci_level);
  fill_interval(a.sigma_r, sr, opt.ci_level);
  a.resamples = static_cast<int>(nd.size());
  return a;
}

}  // namespace granforce
