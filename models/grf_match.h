// --match: the correlation of a given field (a DEM wall) as a target covariance for the GRF.
// The estimator is the reference paper's C(r) = <f_i f_j(r)> / (<f_i><f_j(r)>) (src/correlation.h);
// with μ, σ² the field's force mean and variance, the normalised correlation at the bin centres is
//   ρ̂(r_k) = (C(r_k) - 1) μ² / σ²,   its standard error s_k = SE(C_k) μ²/σ²   (empty bins skipped).
// A measured ρ̂ is noisy and not positive definite as it stands, so the default is a fit of
//   ρ(r) = a g(r) for r > 0, ρ(0) = 1   (nugget 1 - a: uncorrelated point noise, 0 <= a <= 1)
// with g = C/σ² of one positive-definite family of models/grf_covariance.h:
//   exponential   g = exp(-r/ℓ)                       positive correlation decaying with r;
//   oscillation   g = exp(-r²/2ℓ²) J0(2π r/λ)         anti-correlated shells (DEM walls: forces of
//                                                      neighbouring contacts are anti-correlated);
//   hyperuniform  g = (1 - r²/2ℓ²) exp(-r²/2ℓ²)       (α = 2) a negative lobe with ∫ρ d²x = 1 - a.
// Weighted least squares, weights 1/s_k² (pair counts where a bin has no error), the shape
// parameters on log grids (ℓ from 0.05 r_max up to 100 r_max or the measured range, the largest
// bin centre, whichever is less; λ from the Nyquist wavelength of the bins, 2 × corr_bin, up to 40
// r_max), a in closed form clamped to [0, 1]. "auto" (the default) takes the family of least χ²;
// every choice is positive definite.
// Why λ stops at twice the bin width: a shorter wavelength is aliased. Sampled at the bin centres,
// J0(2π r_k/λ) at λ = 0.5 r_max (the grid's end before session 16, with 0.5 r_max bins) is a smooth
// negative dip, and the fit took it on 12 of 34 DEM walls probed (the main job's packings and H4's
// slabs), while the model's C(r) between the centres oscillates on a scale below the contact
// spacing that the data never measured. The GRF grid that resolves it (λ/8) then exceeded the
// FFT's 2^25 nodes on the 10⁶ slab's 490 r_max wall, and every interval of H4 --scale at N = 10⁶
// failed (dem/NOTES.md, session 16).
// Why ℓ stops at the measured range: beyond it the fit extrapolates, and a nearly flat ρ over the
// bins is a wall-wide offset the data cannot tell from a longer length. On the main job's periodic
// 100 x 100 slab walls (C(r) measured to 10 r_max) the fit without that bound chose ℓ = 100 r_max on
// 2 of 3 new slabs (seeds 3 and 4: range about 250 r_max), which is not positive definite under
// minimum-image distances, and the interval model failed (studies/h9_design_coverage.cc).
//   tabulated     ρ̂ itself, linear between bin centres, ρ(0) = 1, 0 at corr_max; the GRF methods
//                 then decide (and say) whether it is positive definite.
// With `gaussian_level` (the marginal map of the surrogate's target PDF), each ρ̂_k is first taken
// to the Gaussian field's level, ρ_Z = g⁻¹(ρ̂_k) (models/marginal_transform.h; its error divided
// by g'(ρ_Z)), and the family is fitted there: the result is the Gaussian field's covariance, to be
// used without pre-warping. Pre-warping a fitted output-level model pointwise can break positive
// definiteness (a negative lobe under a skewed marginal does), fitting at the Gaussian level
// cannot. Together with the field's empirical marginal (EmpiricalPdf) this is the GRF surrogate
// "like the DEM, but a Gaussian copula".
#pragma once

#include <memory>
#include <string>

#include "models/grf_covariance.h"
#include "models/marginal_transform.h"
#include "src/correlation.h"
#include "src/wall_force_field.h"

namespace granforce {

// The fit's outcome, for reports: family, a, ℓ, λ and χ²/dof of the weighted fit.
struct MatchedFit {
  std::string family;
  double amplitude = 0, length = 0, wavelength = 0;
  double chi2_per_dof = 0;
  int bins = 0;
  bool gaussian_level = false;
  int infeasible_bins = 0;  // ρ̂ below g(-1): clipped to ρ_Z = -1
};

// InputError naming `label` if the field has no force variance, no bin has pairs, the model is
// unknown, or the fitted amplitude a is 0 (no correlation to match: use shuffle). `fit`, when
// given, receives the chosen fit (model != tabulated).
std::shared_ptr<const IsotropicCovariance> matched_covariance(
    const WallForceField& field, const CorrelationOptions& options, const std::string& label,
    const std::string& model = "auto", MatchedFit* fit = nullptr, const GaussianMarginalMap* gaussian_level = nullptr);

}  // namespace granforce
