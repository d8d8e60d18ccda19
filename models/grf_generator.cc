#include "models/grf_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "models/grf_exact.h"
#include "models/marginal_transform.h"
#include "models/surrogate_provenance.h"
#include "src/errors.h"
#include "src/text.h"

namespace granforce {
namespace {
// C(r) / C(0): the Gaussian field's own correlation (prewarp = false).
class UnitCovariance final : public IsotropicCovariance {
 public:
  explicit UnitCovariance(std::shared_ptr<const IsotropicCovariance> c) : c_(std::move(c)), c0_((*c_)(0.0)) {}
  double operator()(double r) const override { return (*c_)(r) / c0_; }
  std::string name() const override { return c_->name(); }
  std::map<std::string, std::string> parameters() const override { return c_->parameters(); }
  double range() const override { return c_->range(); }
  double resolution_length() const override { return c_->resolution_length(); }
  double nugget() const override { return c_->nugget() / c0_; }

 private:
  std::shared_ptr<const IsotropicCovariance> c_;
  double c0_;
};

}  // namespace

double sample_correlation(const Eigen::Matrix2Xd& points, const Eigen::VectorXd& values, double lag, double half_width,
                          Eigen::Index max_centres) {
  const Eigen::Index n = values.size();
  const double mean = values.mean();
  const double var = (values.array() - mean).square().mean();
  if (!(var > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double lo = std::max(0.0, lag - half_width), hi = lag + half_width;
  // Bucket grid of side hi.
  const double x0 = points.row(0).minCoeff(), y0 = points.row(1).minCoeff();
  const int nx = std::max(1, static_cast<int>((points.row(0).maxCoeff() - x0) / hi) + 1);
  const int ny = std::max(1, static_cast<int>((points.row(1).maxCoeff() - y0) / hi) + 1);
  std::vector<std::vector<Eigen::Index>> buckets(static_cast<size_t>(nx) * ny);
  auto bx = [&](double x) { return std::min(nx - 1, static_cast<int>((x - x0) / hi)); };
  auto by = [&](double y) { return std::min(ny - 1, static_cast<int>((y - y0) / hi)); };
  for (Eigen::Index k = 0; k < n; ++k)
    buckets[static_cast<size_t>(bx(points(0, k))) * ny + by(points(1, k))].push_back(k);
  const Eigen::Index stride = std::max<Eigen::Index>(1, n / std::max<Eigen::Index>(1, max_centres));
  double sum = 0;
  long count = 0;
  for (Eigen::Index i = 0; i < n; i += stride) {
    const int cx = bx(points(0, i)), cy = by(points(1, i));
    for (int a = std::max(0, cx - 1); a <= std::min(nx - 1, cx + 1); ++a)
      for (int b = std::max(0, cy - 1); b <= std::min(ny - 1, cy + 1); ++b)
        for (Eigen::Index j : buckets[static_cast<size_t>(a) * ny + b]) {
          if (j == i) continue;
          const double d = (points.col(i) - points.col(j)).norm();
          if (d < lo || d > hi) continue;
          sum += (values[i] - mean) * (values[j] - mean);
          ++count;
        }
  }
  return count ? sum / static_cast<double>(count) / var : std::numeric_limits<double>::quiet_NaN();
}

GrfGenerator::GrfGenerator(std::shared_ptr<const IsotropicCovariance> covariance, GrfOptions options)
    : cov_(std::move(covariance)), opt_(std::move(options)) {
  if (!cov_) throw InputError("grf: no covariance given");
  if (opt_.method != "exact" && opt_.method != "fast")
    throw InputError("--method: must be 'exact' or 'fast', not '" + opt_.method + "'");
}

std::map<std::string, std::string> GrfGenerator::parameters() const {
  auto p = cov_->parameters();
  p["method"] = opt_.method;
  p["correlation_of"] = opt_.prewarp ? "output (pre-warped)" : "gaussian field";
  p["covariance_name"] = cov_->name();
  if (opt_.method == "fast") p["grid_spacing"] = opt_.fft.spacing > 0 ? display(opt_.fft.spacing, 6) : "auto";
  if (opt_.marginal) {
    for (const auto& [k, v] : opt_.marginal->parameters()) p["marginal_" + k] = v;
    p["marginal"] = opt_.marginal->name();
  } else {
    p["marginal"] = "empirical";
  }
  return p;
}

WallForceField GrfGenerator::sample(const WallForceField& layout, Rng& rng) const {
  std::shared_ptr<const ForcePdf> marginal = opt_.marginal;
  if (!marginal) marginal = std::make_shared<EmpiricalPdf>(layout.forces, "the layout's forces (--like)");
  auto map = std::make_shared<GaussianMarginalMap>(marginal);
  const WarpedCovariance prewarped(cov_, map);
  const UnitCovariance unit(cov_);
  const IsotropicCovariance& warped = opt_.prewarp ? static_cast<const IsotropicCovariance&>(prewarped) : unit;
  if (opt_.prewarp && !prewarped.feasible()) {
    std::ostringstream s;
    s << "target correlation " << cov_->name() << " is infeasible for the marginal " << marginal->name() << ": at lag "
      << prewarped.worst_infeasible_lag()
      << " it asks for ρ = " << (*cov_)(prewarped.worst_infeasible_lag()) / cov_->variance()
      << ", below the lowest reachable g(-1) = " << map->min_correlation();
    throw NumericalError(s.str());
  }
  Eigen::VectorXd z;
  WallForceField out = layout;
  out.provenance = surrogate_provenance(layout, name(), parameters());
  auto& meta = out.provenance.parameters;
  try {
    if (opt_.method == "exact") {
      const ExactGrf grf(layout.positions, warped, layout.wall);  // minimum-image on a periodic wall
      z = grf.sample(rng);
      meta["jitter"] = display(grf.jitter(), 6);
      meta["stated_cov_error"] = display(grf.jitter(), 6);
    } else {
      const FftGrf grf(layout.wall, layout.positions, warped, opt_.fft);
      z = grf.sample(rng);
      meta["grid_spacing"] = display(grf.spacing(), 6);
      meta["grid"] = std::to_string(grf.grid_x()) + "x" + std::to_string(grf.grid_y());
      meta["torus"] = std::to_string(grf.torus_x()) + "x" + std::to_string(grf.torus_y());
      meta["clipped_eigenvalue_fraction"] = display(grf.negative_fraction(), 6);
      meta["stated_cov_error"] = display(grf.stated_error(), 6);
    }
  } catch (const NumericalError& e) {
    if (!opt_.prewarp) throw;
    throw NumericalError(std::string("the pre-warped Gaussian covariance for target ") + cov_->name() +
                         " and marginal " + marginal->name() +
                         " is infeasible (try --prewarp false: the "
                         "covariance then applies to the Gaussian field): " +
                         e.what());
  }
  // A named PDF gives forces in f* units with mean 1, as the iid generators do (the fitted presets'
  // normalised mean is not 1); an empirical marginal keeps the field's own units.
  const double scale = marginal->name() == "empirical" ? 1.0 : marginal->norm() / marginal->mean();
  for (Eigen::Index i = 0; i < z.size(); ++i) out.forces[i] = scale * std::max(0.0, map->transform(z[i]));
  meta["force_scale"] = display(scale, 6);
  meta["marginal_truncation_error"] = display(map->truncation_error(), 6);
  meta["marginal_min_correlation"] = display(map->min_correlation(), 6);
  const double ell = cov_->resolution_length();
  for (double m : {0.5, 1.0, 2.0, 4.0}) {
    const double r = m * ell;
    const double rho_z = warped(r);
    const double target = opt_.prewarp ? (*cov_)(r) / cov_->variance() : map->output_correlation(rho_z);
    const std::string key = "corr_at_" + display(r, 6) + "_";
    meta[key + "target"] = display(target, 6);
    meta[key + "gaussian"] = display(rho_z, 6);
    meta[key + "achieved"] = display(map->output_correlation(rho_z), 6);
    meta[key + "sample"] = display(sample_correlation(layout.positions, out.forces, r, 0.25 * ell), 6);
  }
  return out;
}

}  // namespace granforce
