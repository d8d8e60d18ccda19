// Small sample statistics shared by the analysers.
#pragma once

#include <vector>

namespace granforce {

// Type-7 (linear interpolation) quantile of an unsorted sample; p in [0, 1]. Reorders `v`. Infinite
// values are allowed and interpolate as limits (between 3 and +inf the quantile is +inf).
double quantile_inplace(std::vector<double>& v, double p);

// Half-width δ_α of the central (1-α) interval of a sample: α = 0 gives half the range,
// otherwise (q(1-α/2) - q(α/2)) / 2 with type-7 quantiles (reference paper, eq. 7). Reorders `v`.
double central_half_width(std::vector<double>& v, double alpha);

// E[max of m iid standard normals] = ∫ x m φ(x) Φ(x)^(m-1) dx (Simpson's rule, |error| < 1e-9).
// The CLT's δ_0 for m cells is σ_P times this: half the expected range of m Gaussian samples.
double expected_normal_maximum(long m);

// Φ⁻¹(p), the standard normal quantile (GSL).
double normal_quantile(double p);

}  // namespace granforce
