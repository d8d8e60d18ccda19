#include "models/grf_match.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "src/errors.h"
#include "src/text.h"

namespace granforce {

namespace {

struct Bins {
  std::vector<double> r, rho, w;
};

// Best a for shape g at the bins (weighted least squares, a clamped to [0, 1]) and its χ².
double fit_amplitude(const Bins& b, const std::vector<double>& g, double& a) {
  double sg = 0, gg = 0;
  for (size_t i = 0; i < b.r.size(); ++i) {
    sg += b.w[i] * b.rho[i] * g[i];
    gg += b.w[i] * g[i] * g[i];
  }
  a = gg > 0 ? std::clamp(sg / gg, 0.0, 1.0) : 0.0;
  double chi2 = 0;
  for (size_t i = 0; i < b.r.size(); ++i) chi2 += b.w[i] * std::pow(b.rho[i] - a * g[i], 2);
  return chi2;
}

// The families' shapes g = C/σ² in closed form (the same formulas as models/grf_covariance.h; the
// chosen fit is built with make_covariance), so the grid search needs no covariance objects.
// Grid search of one family; updates `best` when it finds a lower χ².
void search_family(const Bins& b, const std::string& family, double r_unit, double min_wavelength, MatchedFit& best,
                   double& best_chi2) {
  std::vector<double> lengths, wavelengths{0.0};
  // ℓ up to the measured range (the largest bin), never beyond it: see the header.
  const double max_length = *std::max_element(b.r.begin(), b.r.end());
  for (int k = 0; k < 120; ++k) {
    const double ell = 0.05 * std::pow(2000.0, k / 119.0) * r_unit;
    if (ell <= max_length || lengths.empty()) lengths.push_back(ell);
  }
  if (family == "oscillation") {  // the grid's points from the Nyquist wavelength on (the header says why)
    wavelengths.clear();
    for (int k = 0; k < 60; ++k) {
      const double lambda = 0.5 * std::pow(80.0, k / 59.0) * r_unit;
      if (lambda >= min_wavelength * (1 - 1e-12)) wavelengths.push_back(lambda);
    }
    if (wavelengths.empty()) return;
  }
  const size_t m = b.r.size();
  // J0(2π r_k/λ) once per wavelength.
  std::vector<std::vector<double>> j0(wavelengths.size(), std::vector<double>(m, 1.0));
  if (family == "oscillation")
    for (size_t q = 0; q < wavelengths.size(); ++q)
      for (size_t i = 0; i < m; ++i) j0[q][i] = std::cyl_bessel_j(0.0, 2.0 * M_PI * b.r[i] / wavelengths[q]);
  std::vector<double> g(m);
  for (double ell : lengths)
    for (size_t q = 0; q < wavelengths.size(); ++q) {
      for (size_t i = 0; i < m; ++i) {
        const double u = b.r[i] / ell, h = 0.5 * u * u;
        if (family == "exponential")
          g[i] = std::exp(-u);
        else if (family == "oscillation")
          g[i] = std::exp(-h) * j0[q][i];
        else
          g[i] = (1.0 - h) * std::exp(-h);  // hyperuniform, α = 2
      }
      double a = 0;
      const double chi2 = fit_amplitude(b, g, a);
      if (chi2 < best_chi2) {
        best_chi2 = chi2;
        best = {family, a, ell, wavelengths[q], 0.0, static_cast<int>(m)};
      }
    }
}

}  // namespace

std::shared_ptr<const IsotropicCovariance> matched_covariance(const WallForceField& field,
                                                              const CorrelationOptions& options,
                                                              const std::string& label, const std::string& model,
                                                              MatchedFit* fit,
                                                              const GaussianMarginalMap* gaussian_level) {
  const std::vector<std::string> families = {"exponential", "oscillation", "hyperuniform"};
  const bool known =
      model == "auto" || model == "tabulated" || std::find(families.begin(), families.end(), model) != families.end();
  if (!known)
    throw InputError("--match-model: must be auto, exponential, oscillation, hyperuniform or tabulated, not '" + model +
                     "'");
  const double mu = field.forces.mean();
  const double var = (field.forces.array() - mu).square().mean();
  if (!(var > 0)) throw InputError(label + ": the field's forces have no variance; nothing to match");
  const double scale = mu * mu / var;
  const auto corr = correlation_function({field}, options);
  Bins b;
  for (const auto& c : corr) {
    if (c.pairs == 0 || !std::isfinite(c.c)) continue;
    b.r.push_back(c.r_star * field.wall.r_max);
    b.rho.push_back((c.c - 1.0) * scale);
    const double se = c.c_stderr * scale;
    b.w.push_back(std::isfinite(se) && se > 0 ? 1.0 / (se * se) : static_cast<double>(c.pairs));
  }
  if (b.r.empty()) throw InputError(label + ": no pair of contacts within --match-max; cannot estimate C(r)");
  int infeasible = 0;
  if (gaussian_level) {
    for (size_t k = 0; k < b.r.size(); ++k) {
      bool feasible = true;
      double rz = gaussian_level->gaussian_correlation(std::clamp(b.rho[k], -1.0, 1.0), &feasible);
      if (!feasible) {
        rz = -1.0;
        ++infeasible;
      }
      const double e = 1e-4, lo = std::max(-1.0, rz - e), hi = std::min(1.0, rz + e);
      const double slope =
          (gaussian_level->output_correlation(hi) - gaussian_level->output_correlation(lo)) / (hi - lo);
      b.rho[k] = rz;
      b.w[k] *= slope * slope;  // SE(ρ_Z) = SE(ρ̂) / g'(ρ_Z)
    }
  }
  const std::string level = gaussian_level ? "gaussian-level " : "";
  if (model == "tabulated") {
    std::vector<double> tr{0.0}, tc{1.0};
    for (size_t k = 0; k < b.r.size(); ++k)
      if (b.r[k] > tr.back()) tr.push_back(b.r[k]), tc.push_back(b.rho[k]);
    tr.push_back(std::max(options.corr_max * field.wall.r_max, tr.back() * 1.01));
    tc.push_back(0.0);
    // Resolution 4 bins: the default FFT spacing (resolution / 8) is half a bin.
    return std::make_shared<TabulatedCovariance>(tr, tc, level + "matched-tabulated(" + label + ")",
                                                 4 * options.corr_bin * field.wall.r_max);
  }
  MatchedFit best;
  double best_chi2 = INFINITY;
  const double nyquist = 2 * options.corr_bin * field.wall.r_max;
  for (const auto& f : families)
    if (model == "auto" || model == f) search_family(b, f, field.wall.r_max, nyquist, best, best_chi2);
  if (!(best.amplitude > 1e-6))
    throw InputError(label + ": the fitted correlation amplitude is 0 (no spatial correlation to match; use shuffle)");
  const int dof = std::max(1, static_cast<int>(b.r.size()) - (best.family == "oscillation" ? 3 : 2));
  best.chi2_per_dof = best_chi2 / dof;
  best.gaussian_level = gaussian_level != nullptr;
  best.infeasible_bins = infeasible;
  if (fit) *fit = best;
  CovarianceSpec s;
  s.family = best.family;
  s.variance = best.amplitude;
  s.length = best.length;
  if (best.family == "oscillation") s.wavelength = best.wavelength;
  if (best.family == "hyperuniform") s.alpha = 2.0;
  std::ostringstream name;
  name << level << "matched(" << label << ": " << display(best.amplitude, 4) << " " << best.family
       << "(l=" << display(best.length, 4);
  if (best.family == "oscillation") name << ", lambda=" << display(best.wavelength, 4);
  name << ") + nugget " << display(1 - best.amplitude, 4) << "; chi2/dof " << display(best.chi2_per_dof, 4);
  if (infeasible > 0) name << "; " << infeasible << " bins below the marginal's g(-1), clipped";
  name << ")";
  return std::make_shared<NuggetCovariance>(make_covariance(s), 1.0 - best.amplitude, name.str());
}

}  // namespace granforce
