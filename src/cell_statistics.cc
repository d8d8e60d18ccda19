#include "src/cell_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <tuple>

#include "src/errors.h"
#include "src/rng.h"
#include "src/sample_statistics.h"
#include "src/text.h"

namespace granforce {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kIntervalStreams = 0x696e7476ULL << 32;  // "intv"
constexpr std::uint64_t kNullStreams = 0x6e756c6cULL << 32;      // "null"; null i adds i << 24

// One radius from the values of its cells.
void fill_radius(RadiusStatistics& r, const std::vector<double>& n_of, std::vector<double>& values, double alpha,
                 double tolerance) {
  const double m = static_cast<double>(values.size());
  double sn = 0, sn2 = 0, sp = 0, sp2 = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    sn += n_of[i];
    sn2 += n_of[i] * n_of[i];
    sp += values[i];
    sp2 += values[i] * values[i];
  }
  r.cells = static_cast<long>(values.size());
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
}

void fill_references(RadiusStatistics& r, double alpha, double force_mean, double force_sigma, double r_unit,
                     double wall_contacts) {
  const double cv = force_mean > 0 ? force_sigma / force_mean : 0;
  r.clt_sigma_rel = r.mean_n > 0 ? cv / std::sqrt(r.mean_n) : 0;
  const double z = alpha > 0 ? normal_quantile(1.0 - alpha / 2) : expected_normal_maximum(r.cells);
  r.clt_delta_rel = z * r.clt_sigma_rel;
  if (wall_contacts > 1) {
    r.covered_fraction = r.mean_n / wall_contacts;
    r.fpc_sigma_rel = r.clt_sigma_rel * std::sqrt(std::max(0.0, (wall_contacts - r.mean_n) / (wall_contacts - 1)));
  }
  const double radius = r.r_star * r_unit;
  r.compound_sigma_p =
      std::sqrt(r.mean_n * force_sigma * force_sigma + r.var_n * force_mean * force_mean) / (kPi * radius * radius);
}

// The points of the two power laws over the fit range.
struct PowerLawPoints {
  std::vector<double> n, delta, r, sigma;
};

PowerLawPoints fit_points(const std::vector<RadiusStatistics>& radii, double n_min) {
  PowerLawPoints p;
  for (const auto& s : radii)
    if (s.mean_n >= n_min && s.delta_rel > 0 && s.sigma_rel > 0) {
      p.n.push_back(s.mean_n);
      p.delta.push_back(s.delta_rel);
      p.r.push_back(s.r_star);
      p.sigma.push_back(s.sigma_rel);
    }
  return p;
}

void require_points(const PowerLawPoints& p, double n_min, const char* what) {
  if (p.n.size() < 3) {
    std::ostringstream m;
    m << what << " exponent: fewer than three radii with <n> >= " << n_min
      << " and a positive spread (raise --r-max or lower --n-min)";
    throw NumericalError(m.str());
  }
}

// Exponents of one set of per-radius statistics; NaN when there are too few usable radii.
std::pair<double, double> exponents_or_nan(const std::vector<RadiusStatistics>& r, double n_min) {
  const PowerLawPoints p = fit_points(r, n_min);
  if (p.n.size() < 3) return {kNoValue, kNoValue};
  try {
    const double b = fit_power_law(p.n, p.delta).exponent;
    return {1.0 / b, fit_power_law(p.r, p.sigma).exponent};
  } catch (const std::exception&) {
    return {kNoValue, kNoValue};
  }
}

void set_least_squares(ExponentEstimate& e, const PowerLawFit& f) {
  e.value = f.exponent;
  e.lsq_stderr = f.exponent_stderr;
  e.lsq_ci_low = f.ci_low;
  e.lsq_ci_high = f.ci_high;
}

// The pivot interval: the model's realisations estimate the law of θ̂ - E[θ̂], so
//   [θ̂ - (q_{1-a/2} - m*), θ̂ - (q_{a/2} - m*)],  m* the realisations' mean, q their quantiles.
// Quantiles rather than ± z·sd: the exponents of range statistics have heavy tails, which inflate
// the sd (a normal interval over-covered, 98-100 %) while the quantiles follow the shape.
// With `reciprocal` (s = 1/b), the pivot is taken on the slope b, which is well behaved, and
// mapped back: s ∈ [1/b_high, 1/b_low] while b's interval stays below 0; when it reaches 0, s is
// unbounded and the interval is the whole line (±inf). The target is then s* = 1/E[b̂].
void set_interval(ExponentEstimate& e, const std::vector<double>& v, double level, int needed, bool reciprocal) {
  std::vector<double> ok;
  for (double x : v)
    if (std::isfinite(x) && x != 0) ok.push_back(reciprocal ? 1.0 / x : x);
  if (static_cast<int>(ok.size()) < needed) {
    e.no_interval = "only " + std::to_string(ok.size()) + " of " + std::to_string(v.size()) +
                    " interval realisations gave an exponent (need " + std::to_string(needed) + ")";
    return;
  }
  const double value = reciprocal ? 1.0 / e.value : e.value;
  double m = 0, m2 = 0;
  for (double x : ok) m += x;
  m /= static_cast<double>(ok.size());
  for (double x : ok) m2 += (x - m) * (x - m);
  const double sd = std::sqrt(m2 / static_cast<double>(ok.size() - 1));
  const double tail = (1 - level) / 2;
  const double q_low = quantile_inplace(ok, tail), q_high = quantile_inplace(ok, 1 - tail);
  const double lo = value - (q_high - m), hi = value - (q_low - m);
  e.has_interval = true;
  if (!reciprocal) {
    e.model_stderr = sd;
    e.ci_low = lo;
    e.ci_high = hi;
    return;
  }
  e.model_stderr = sd / (value * value);  // delta method, for reports
  if (lo * hi > 0) {
    e.ci_low = 1.0 / hi;
    e.ci_high = 1.0 / lo;
  } else {
    e.ci_low = -std::numeric_limits<double>::infinity();
    e.ci_high = std::numeric_limits<double>::infinity();
  }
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

std::vector<RadiusStatistics> radius_statistics(const CellLayout& l, const CellSums& sums, int b, double alpha,
                                                double force_mean, double force_sigma, bool references,
                                                double tolerance) {
  std::vector<RadiusStatistics> out(l.r_star.size());
  double wall_contacts = 0;
  for (long n : l.wall_contacts) wall_contacts += static_cast<double>(n);
  wall_contacts /= static_cast<double>(std::max<size_t>(1, l.wall_contacts.size()));
  const bool need_values = alpha > 0 || tolerance > 0;
  if (need_values && sums.values.empty())
    throw NumericalError("radius statistics: a quantile or coverage needs the sweep's values (keep_values)");
  const double m = static_cast<double>(l.used.size());
  std::vector<double> values;
  for (size_t k = 0; k < l.r_star.size(); ++k) {
    RadiusStatistics& r = out[k];
    r.r_star = l.r_star[k];
    if (l.used.empty()) continue;
    const std::size_t i = sums.at(b, static_cast<int>(k));
    r.cells = static_cast<long>(l.used.size());
    r.mean_n = l.count_sum[k] / m;
    r.var_n = std::max(0.0, l.count_sum2[k] / m - r.mean_n * r.mean_n);
    r.mu_p = sums.sum[i] / m;
    r.sigma_p = std::sqrt(std::max(0.0, sums.sum2[i] / m - r.mu_p * r.mu_p));  // population σ, as the paper
    if (need_values) values = sums.values[i];
    if (tolerance > 0) {
      long inside = 0;
      for (double p : values) inside += std::abs(p - r.mu_p) <= tolerance * r.mu_p;
      r.coverage = static_cast<double>(inside) / m;
    }
    r.delta_alpha = alpha > 0 ? central_half_width(values, alpha) : 0.5 * (sums.max[i] - sums.min[i]);
    r.delta_rel = r.mu_p > 0 ? r.delta_alpha / r.mu_p : 0;
    r.sigma_rel = r.mu_p > 0 ? r.sigma_p / r.mu_p : 0;
    if (references) fill_references(r, alpha, force_mean, force_sigma, l.r_unit, wall_contacts);
  }
  return out;
}

std::vector<RadiusStatistics> radius_statistics(const CellLayout& l, const std::vector<WallForceField>& walls,
                                                double alpha, double force_mean, double force_sigma, bool references,
                                                double tolerance) {
  std::vector<const Eigen::VectorXd*> f;
  for (const auto& w : walls) f.push_back(&w.forces);
  const CellSums sums = l.sweep({f}, alpha > 0 || tolerance > 0);
  return radius_statistics(l, sums, 0, alpha, force_mean, force_sigma, references, tolerance);
}

void sweep_realisations(const CellLayout& layout, const ForceEnsemble& model, int realisations, std::uint64_t seed,
                        std::uint64_t stream_base, bool keep_values, const RealisationVisit& visit,
                        ProgressLine* progress, RealisationStore* store) {
  // Kept values (quantiles, coverage) cost fields x radii x cells doubles: smaller blocks then.
  int block = kRealisationBlock;
  if (keep_values) {
    const double per_field = 8.0 * static_cast<double>(layout.r_star.size()) * static_cast<double>(layout.cells());
    block = static_cast<int>(std::clamp(std::floor(2.5e8 / per_field), 1.0, static_cast<double>(kRealisationBlock)));
  }
  for (int k0 = 0; k0 < realisations; k0 += block) {
    const int b_count = std::min(block, realisations - k0);
    std::vector<std::vector<Eigen::VectorXd>> forces(static_cast<size_t>(b_count));
#pragma omp parallel for schedule(dynamic)
    for (int b = 0; b < b_count; ++b) {
      const std::uint64_t stream = stream_base + static_cast<std::uint64_t>(k0 + b);
      if (store) {
        forces[static_cast<size_t>(b)] = store->draw(model, seed, stream);
      } else {
        Rng rng = make_stream(seed, stream);
        forces[static_cast<size_t>(b)] = model.draw(rng);
      }
    }
    std::vector<std::vector<const Eigen::VectorXd*>> fields(static_cast<size_t>(b_count));
    for (int b = 0; b < b_count; ++b)
      for (const auto& v : forces[static_cast<size_t>(b)]) fields[static_cast<size_t>(b)].push_back(&v);
    const CellSums sums = layout.sweep(fields, keep_values);
#pragma omp parallel for schedule(dynamic)
    for (int b = 0; b < b_count; ++b) visit(k0 + b, forces[static_cast<size_t>(b)], sums, b);
    if (progress) progress->advance(k0 + b_count);
  }
}

std::vector<RadiusStatistics> radius_statistics(const CellSamples& s, const std::vector<std::vector<int>>& rows,
                                                double alpha, double force_mean, double force_sigma, bool references,
                                                double tolerance) {
  std::vector<RadiusStatistics> out(s.r_star.size());
  std::vector<double> values, n_of;
  for (size_t k = 0; k < s.r_star.size(); ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    RadiusStatistics& r = out[k];
    r.r_star = s.r_star[k];
    if (rows[k].empty()) continue;
    values.clear();
    n_of.clear();
    for (int c : rows[k]) {
      values.push_back(s.pressure(c, kk));
      n_of.push_back(s.count(c, kk));
    }
    fill_radius(r, n_of, values, alpha, tolerance);
    if (references) fill_references(r, alpha, force_mean, force_sigma, s.r_unit, 0);
  }
  return out;
}

PowerLawFit n_delta_fit(const std::vector<RadiusStatistics>& r, double n_min, double confidence) {
  const PowerLawPoints p = fit_points(r, n_min);
  require_points(p, n_min, "n(δ)");
  // ln δ = a + b ln n  ⇔  n = A δ^s with s = 1/b, A = exp(-a/b).
  const PowerLawFit inv = fit_power_law(p.n, p.delta, {}, confidence);
  if (!(inv.exponent < 0 || inv.exponent > 0)) throw NumericalError("n(δ) exponent: δ does not change with <n>");
  PowerLawFit f = inv;
  const double b = inv.exponent;
  f.exponent = 1.0 / b;
  f.exponent_stderr = inv.exponent_stderr / (b * b);
  // The interval of b maps to one of s when it does not contain 0; otherwise s is unbounded.
  if (inv.ci_low * inv.ci_high > 0) {
    f.ci_low = std::min(1.0 / inv.ci_low, 1.0 / inv.ci_high);
    f.ci_high = std::max(1.0 / inv.ci_low, 1.0 / inv.ci_high);
  } else {
    f.ci_low = -std::numeric_limits<double>::infinity();
    f.ci_high = std::numeric_limits<double>::infinity();
  }
  f.prefactor = std::exp(-std::log(inv.prefactor) / b);
  f.prefactor_stderr = kNoValue;
  return f;
}

PowerLawFit sigma_r_fit(const std::vector<RadiusStatistics>& r, double n_min, double confidence) {
  const PowerLawPoints p = fit_points(r, n_min);
  require_points(p, n_min, "σ(R)");
  return fit_power_law(p.r, p.sigma, {}, confidence);
}

EnsembleExponents ensemble_exponents(const CellLayout& layout, const ForceEnsemble& model, int realisations,
                                     double alpha, double n_min, std::uint64_t seed, std::uint64_t stream_base,
                                     ProgressLine* progress, RealisationStore* store) {
  EnsembleExponents e;
  e.n_delta.assign(static_cast<size_t>(std::max(0, realisations)), kNoValue);
  e.sigma_r = e.n_delta;
  sweep_realisations(
      layout, model, realisations, seed, stream_base, alpha > 0,
      [&](int k, const std::vector<Eigen::VectorXd>&, const CellSums& sums, int b) {
        const auto st = radius_statistics(layout, sums, b, alpha, 0, 0, false);
        std::tie(e.n_delta[static_cast<size_t>(k)], e.sigma_r[static_cast<size_t>(k)]) = exponents_or_nan(st, n_min);
      },
      progress, store);
  for (size_t k = 0; k < e.n_delta.size(); ++k)
    e.failed += !(std::isfinite(e.n_delta[k]) && std::isfinite(e.sigma_r[k]));
  return e;
}

std::string interval_model_check(const std::string& what, double observed, const std::vector<double>& realisations) {
  std::vector<double> r, ranked;  // ranked: +-inf as the largest finite values, so rank_test counts them
  for (double x : realisations)
    if (!std::isnan(x)) {
      r.push_back(x);
      ranked.push_back(std::isinf(x) ? std::copysign(std::numeric_limits<double>::max(), x) : x);
    }
  const NullStatistic t = rank_test(observed, ranked);
  if (!(t.p_value < kModelCheckP)) return "";
  auto q = [&](double f) {  // type-7, the quantile every interval here uses
    const double v = quantile_inplace(r, f);
    return std::isinf(v) ? std::string(v > 0 ? "inf" : "-inf") : display(v, 4);
  };
  return "the interval model does not reproduce " + what + ": its " + std::to_string(r.size()) +
         " realisations give " + q(0.5) + " (95 % of them in [" + q(0.025) + ", " + q(0.975) + "]) where the walls give " +
         display(observed, 4) + " (rank p = " + display(t.p_value, 2) +
         "); the interval's width is that model's, which misses these walls' statistics at this scale: read the "
         "interval as indicative";
}

NullStatistic rank_test(double observed, const std::vector<double>& ensemble) {
  NullStatistic s;
  s.observed = observed;
  std::vector<double> ok;
  for (double x : ensemble)
    if (std::isfinite(x)) ok.push_back(x);
  if (ok.empty() || !std::isfinite(observed)) return s;
  long below = 0, above = 0;
  double m = 0, m2 = 0;
  for (double x : ok) {
    below += x <= observed;
    above += x >= observed;
    m += x;
  }
  m /= static_cast<double>(ok.size());
  for (double x : ok) m2 += (x - m) * (x - m);
  s.mean = m;
  s.sd = ok.size() > 1 ? std::sqrt(m2 / static_cast<double>(ok.size() - 1)) : kNoValue;
  const double k1 = static_cast<double>(ok.size()) + 1;
  s.p_value = std::min(1.0, 2.0 * static_cast<double>(std::min(below, above) + 1) / k1);
  return s;
}

CellAnalysis analyse_pressure_cells(const std::vector<WallForceField>& walls, const AnalysisOptions& opt) {
  if (walls.empty()) throw InputError("no wall force fields to analyse");
  if (!(opt.alpha >= 0 && opt.alpha < 1)) throw InputError("--alpha must be in [0, 1)");
  if (!(opt.n_min >= 1)) throw InputError("--n-min must be >= 1");
  if (opt.bootstrap != 0 && opt.bootstrap < kMinIntervalRealisations)
    throw InputError("--bootstrap " + std::to_string(opt.bootstrap) + ": an interval needs at least " +
                     std::to_string(kMinIntervalRealisations) + " realisations (0: no interval)");
  if (!opt.nulls.empty() && opt.ensemble < 19)
    throw InputError("--ensemble " + std::to_string(opt.ensemble) +
                     ": a two-sided rank test at 5 % needs at least 39 realisations; 19 is the floor");
  CellAnalysis a;
  a.walls = static_cast<long>(walls.size());
  a.n_min = opt.n_min;
  pooled_force_moments(walls, a.force_mean, a.force_sigma, a.contacts);

  CellOptions copt = opt.cells;
  copt.seed = opt.seed;
  const CellLayout layout = make_cell_layout(walls, copt);
  if (opt.progress)
    std::fprintf(stderr, "analyze: %ld centres, %ld cells, <n> = %.4g at R*_max\n", layout.centres(), layout.cells(),
                 layout.count_sum.back() / static_cast<double>(std::max(1L, layout.cells())));
  a.centres = layout.centres();
  a.cells_used = static_cast<long>(layout.used.size());
  if (layout.estimator == CellEstimator::independent) {
    if (a.cells_used < kMinIndependentCells) {
      std::ostringstream m;
      m << "--cells independent: only " << a.cells_used
        << " non-overlapping cells of radius R*_max = " << opt.cells.r_max << " fit on these walls (the minimum is "
        << kMinIndependentCells << "); lower --r-max or add walls";
      throw InputError(m.str());
    }
    if (a.cells_used < kFewCells)
      a.warnings.push_back("only " + std::to_string(a.cells_used) + " independent cells (fewer than " +
                           std::to_string(kFewCells) + "): δ_α rests on few values");
  }
  a.radii = radius_statistics(layout, walls, opt.alpha, a.force_mean, a.force_sigma);
  for (const auto& r : a.radii)
    if (r.cells < 2)
      throw NumericalError("R* = " + std::to_string(r.r_star) + " has fewer than two cells: no spread to measure");
  a.covered_fraction = a.radii.back().covered_fraction;
  if (a.covered_fraction > kCoveredFractionFlag)
    a.warnings.push_back("a cell at R*_max holds " + percent(a.covered_fraction, 1) +
                         " of a wall's contacts (more than " + percent(kCoveredFractionFlag, 1) +
                         "): finite-population effects steepen σ_P(R)");
  {
    const PowerLawPoints p = fit_points(a.radii, opt.n_min);
    a.fit_points = static_cast<int>(p.n.size());
    a.fit_start_r_star = p.r.empty() ? kNoValue : p.r.front();
  }
  set_least_squares(a.n_delta, n_delta_fit(a.radii, opt.n_min, opt.ci_level));
  set_least_squares(a.sigma_r, sigma_r_fit(a.radii, opt.n_min, opt.ci_level));

  // Interval: the model's realisations on the same positions.
  const int needed = (9 * std::max(opt.bootstrap, 1) + 9) / 10;  // at most 10 % failed realisations
  if (opt.bootstrap == 0 || !opt.interval_model) {
    a.n_delta.no_interval = a.sigma_r.no_interval =
        opt.bootstrap == 0 ? "no interval asked (--bootstrap 0)" : "no interval model given";
  } else {
    if (opt.progress) std::fprintf(stderr, "analyze: the interval model (correlogram test, fit)\n");
    const auto model = opt.interval_model(walls);
    a.interval_method = "parametric bootstrap on the input's positions: " + model->description() +
                        "; pivot interval from the realisations' quantiles";
    ProgressLine line("analyze: interval realisations", opt.bootstrap, opt.progress);
    const auto e = ensemble_exponents(layout, *model, opt.bootstrap, opt.alpha, opt.n_min, opt.seed,
                                      kIntervalStreams, &line, opt.realisations);
    a.interval_realisations = opt.bootstrap - e.failed;
    set_interval(a.n_delta, e.n_delta, opt.ci_level, needed, true);
    set_interval(a.sigma_r, e.sigma_r, opt.ci_level, needed, false);
    for (const auto& [what, value, real] : {std::tuple{"the exponent s of <n> ~ delta^s", a.n_delta.value, &e.n_delta},
                                            std::tuple{"the exponent t of sigma_P ~ R*^t", a.sigma_r.value, &e.sigma_r}})
      if (auto w = interval_model_check(what, value, *real); !w.empty()) a.warnings.push_back(w);
  }
  // Null tests.
  for (size_t i = 0; i < opt.nulls.size(); ++i) {
    const auto model = opt.nulls[i](walls);
    ProgressLine line("analyze: null " + model->name() + " realisations", opt.ensemble, opt.progress);
    const auto e = ensemble_exponents(layout, *model, opt.ensemble, opt.alpha, opt.n_min, opt.seed,
                                      kNullStreams + (static_cast<std::uint64_t>(i) << 24), &line,
                                      opt.realisations);
    NullTest t;
    t.model = model->name();
    t.description = model->description();
    t.failed = e.failed;
    t.realisations = opt.ensemble - e.failed;
    t.n_delta = rank_test(a.n_delta.value, e.n_delta);
    t.sigma_r = rank_test(a.sigma_r.value, e.sigma_r);
    a.null_tests.push_back(t);
  }
  return a;
}

}  // namespace granforce
