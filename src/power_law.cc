#include "src/power_law.h"

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <string>

#include "src/errors.h"

namespace granforce {

PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& y_stderr, double confidence) {
  const std::size_t n = x.size();
  if (y.size() != n || (!y_stderr.empty() && y_stderr.size() != n))
    throw InputError("power-law fit: x, y and errors differ in length");
  if (n < 3) throw InputError("power-law fit: needs at least 3 points, got " + std::to_string(n));
  if (!(confidence > 0 && confidence < 1)) throw InputError("power-law fit: confidence must lie in (0, 1)");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(x[i] > 0) || !(y[i] > 0) || !std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw InputError("power-law fit: point " + std::to_string(i) + " is not positive and finite");
    if (!y_stderr.empty() && !(y_stderr[i] > 0 && std::isfinite(y_stderr[i])))
      throw InputError("power-law fit: error of point " + std::to_string(i) + " is not positive");
  }
  // Weighted means first, then centred sums: stable when ln x is far from 0.
  double sw = 0, mu = 0, mv = 0;
  std::vector<double> u(n), v(n), w(n);
  for (std::size_t i = 0; i < n; ++i) {
    u[i] = std::log(x[i]);
    v[i] = std::log(y[i]);
    const double s = y_stderr.empty() ? 1.0 : y_stderr[i] / y[i];
    w[i] = 1.0 / (s * s);
    sw += w[i];
    mu += w[i] * u[i];
    mv += w[i] * v[i];
  }
  mu /= sw;
  mv /= sw;
  double suu = 0, suv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    suu += w[i] * (u[i] - mu) * (u[i] - mu);
    suv += w[i] * (u[i] - mu) * (v[i] - mv);
  }
  if (!(suu > 1e-300 * sw)) throw NumericalError("power-law fit: all x are equal, the exponent is undetermined");
  const double k = suv / suu, log_a = mv - k * mu;
  double ssr = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = v[i] - log_a - k * u[i];
    ssr += w[i] * r * r;
  }
  PowerLawFit f;
  f.points = static_cast<int>(n);
  f.dof = static_cast<int>(n) - 2;
  f.weighted = !y_stderr.empty();
  f.confidence = confidence;
  f.chi2_per_dof = ssr / f.dof;
  // Covariance of (ln A, k) for unit weights' scale: (XᵀWX)⁻¹ with X = [1, u].
  const double var_k0 = 1.0 / suu, var_a0 = 1.0 / sw + mu * mu / suu, cov0 = -mu / suu;
  const double scale = f.weighted ? std::max(1.0, f.chi2_per_dof) : f.chi2_per_dof;
  f.exponent = k;
  f.exponent_stderr = std::sqrt(var_k0 * scale);
  f.prefactor = std::exp(log_a);
  f.prefactor_stderr = f.prefactor * std::sqrt(var_a0 * scale);
  f.correlation = cov0 / std::sqrt(var_a0 * var_k0);
  const double tail = 0.5 * (1 + confidence);
  const double z = f.weighted ? boost::math::quantile(boost::math::normal(), tail)
                              : boost::math::quantile(boost::math::students_t(f.dof), tail);
  f.ci_low = f.exponent - z * f.exponent_stderr;
  f.ci_high = f.exponent + z * f.exponent_stderr;
  return f;
}

}  // namespace granforce
