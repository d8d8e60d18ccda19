#include "src/sample_statistics.h"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>

#include "src/errors.h"

namespace granforce {

double quantile_inplace(std::vector<double>& v, double p) {
  if (v.empty()) throw NumericalError("quantile of an empty sample");
  const double h = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(h));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(lo), v.end());
  const double a = v[lo];
  if (lo + 1 >= v.size()) return a;
  const double b = *std::min_element(v.begin() + static_cast<long>(lo) + 1, v.end());
  const double frac = h - static_cast<double>(lo);
  // Written so that +-inf values interpolate as limits (a finite a and b = +inf give +inf for any
  // frac > 0; equal ends give that end), where a + frac (b - a) alone would give NaN.
  if (frac == 0 || a == b) return a;
  return a + frac * (b - a);
}

double central_half_width(std::vector<double>& v, double alpha) {
  if (v.empty()) throw NumericalError("interval of an empty sample");
  if (alpha <= 0) {
    const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
    return 0.5 * (*mx - *mn);
  }
  const double hi = quantile_inplace(v, 1.0 - alpha / 2);
  const double lo = quantile_inplace(v, alpha / 2);
  return 0.5 * (hi - lo);
}

double expected_normal_maximum(long m) {
  if (m <= 1) return 0.0;
  const double a = -12.0, b = 12.0;
  const int steps = 8000;  // even; the integrand is smooth and negligible beyond ±12
  const double h = (b - a) / steps;
  const double md = static_cast<double>(m);
  auto f = [&](double x) {
    const double phi = std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI);
    return x * md * phi * std::pow(gsl_cdf_ugaussian_P(x), md - 1.0);
  };
  double s = f(a) + f(b);
  for (int i = 1; i < steps; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

double normal_quantile(double p) { return gsl_cdf_ugaussian_Pinv(p); }

}  // namespace granforce
