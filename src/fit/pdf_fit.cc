#include "src/fit/pdf_fit.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/random/binomial_distribution.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/poisson_distribution.hpp>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "src/errors.h"
#include "src/fit/jet_special.h"
#include "src/fit/pdf_formulas.h"
#include "src/rng.h"

namespace granforce::fit {

// ---- names ------------------------------------------------------------------------------------

PdfModel parse_pdf_model(const std::string& s) {
  if (s == "fitted") return PdfModel::fitted;
  if (s == "qmodel") return PdfModel::qmodel;
  throw InputError("--model: '" + s + "' is not one of fitted, qmodel");
}
FitMethod parse_fit_method(const std::string& s) {
  if (s == "poisson") return FitMethod::poisson;
  if (s == "lsq") return FitMethod::lsq;
  if (s == "mle") return FitMethod::mle;
  throw InputError("--method: '" + s + "' is not one of poisson, lsq, mle");
}
std::string to_string(PdfModel m) { return m == PdfModel::fitted ? "fitted" : "qmodel"; }
std::string to_string(FitMethod m) {
  return m == FitMethod::poisson ? "poisson" : m == FitMethod::lsq ? "lsq" : "mle";
}
std::vector<std::string> parameter_names(PdfModel m) {
  if (m == PdfModel::fitted) return {"a", "b", "c", "d"};
  return {"C"};
}

double FitParameter::relative_error() const { return std_error / std::abs(value); }

const FitParameter& PdfFit::parameter(const std::string& name) const {
  for (const auto& p : parameters)
    if (p.name == name) return p;
  throw InputError("fit has no parameter '" + name + "'");
}
std::vector<double> PdfFit::values() const {
  std::vector<double> v;
  for (const auto& p : parameters) v.push_back(p.value);
  return v;
}

namespace {

// ---- model policies: free parameters -> full parameters, bin probability, density -------------

// mean(d) = ∫f p/∫p for fixed (a, b): strictly decreasing in d (d tilts p exponentially, and
// d mean/dd = -Var < 0), so mean(d) = 1 has at most one root; bisection on ln d, then Newton.
double solve_d_for_unit_mean(double a, double b) {
  auto gap = [&](double d) {
    const double m0 = fitted_norm_over_c(a, b, d);
    return fitted_first_moment_over_c(a, b, d) / m0 - 1;
  };
  double lo = std::log(1e-3), hi = std::log(1e3);
  if (!(gap(std::exp(lo)) > 0) || !(gap(std::exp(hi)) < 0)) return std::nan("");
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (gap(std::exp(mid)) > 0 ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

struct Fitted4 {
  static constexpr int kFree = 4, kFull = 4;
  static constexpr bool kNormalised = false;  // extended likelihood: c carries ∫p
  template <typename T>
  static bool expand(const T* th, T* full) {
    for (int i = 0; i < 4; ++i) full[i] = th[i];
    return value_of(th[2]) > 0 && value_of(th[3]) > 0 &&
           fitted_bracket_min(value_of(th[0]), value_of(th[1])) >= 0;
  }
  template <typename T>
  static T bin_probability(const T* p, double lo, double hi) {
    return fitted_upper_tail(p[0], p[1], p[2], p[3], lo) -
           fitted_upper_tail(p[0], p[1], p[2], p[3], hi);
  }
  template <typename T>
  static T pdf(const T* p, double f) {
    return fitted_pdf(p[0], p[1], p[2], p[3], f);
  }
  template <typename T>
  static T norm(const T* p) {
    return p[2] * fitted_norm_over_c(p[0], p[1], p[3]);
  }
};

struct FittedEliminated {
  static constexpr int kFree = 2, kFull = 4;
  static constexpr bool kNormalised = true;
  template <typename T>
  static bool expand(const T* th, T* full) {
    const double a0 = value_of(th[0]), b0 = value_of(th[1]);
    if (!(a0 >= 0) || !(fitted_bracket_min(a0, b0) >= 0)) return false;
    const double d0 = solve_d_for_unit_mean(a0, b0);
    if (!std::isfinite(d0)) return false;
    // h(a, b, d) = ∫f p/c - ∫p/c; one Newton step in T gives d's derivatives by the implicit
    // function theorem: ∂d/∂θ = -(∂h/∂θ)/(∂h/∂d).
    using J1 = ceres::Jet<double, 1>;
    const J1 dj(d0, 0);
    const J1 aj(a0), bj(b0);
    const J1 hj = fitted_first_moment_over_c(aj, bj, dj) - fitted_norm_over_c(aj, bj, dj);
    const double h_d = hj.v[0];
    if (!(std::abs(h_d) > 0)) return false;
    const T dT(d0);
    const T h = fitted_first_moment_over_c(th[0], th[1], dT) - fitted_norm_over_c(th[0], th[1], dT);
    const T d = dT - h / h_d;
    const T m0 = fitted_norm_over_c(th[0], th[1], d);
    if (!(value_of(m0) > 0)) return false;
    full[0] = th[0];
    full[1] = th[1];
    full[2] = 1.0 / m0;
    full[3] = d;
    return true;
  }
  template <typename T>
  static T bin_probability(const T* p, double lo, double hi) {
    return Fitted4::bin_probability(p, lo, hi);
  }
  template <typename T>
  static T pdf(const T* p, double f) {
    return Fitted4::pdf(p, f);
  }
  template <typename T>
  static T norm(const T*) {
    return T(1.0);
  }
};

struct QModel {
  static constexpr int kFree = 1, kFull = 1;
  static constexpr bool kNormalised = true;
  template <typename T>
  static bool expand(const T* th, T* full) {
    full[0] = th[0];
    return value_of(th[0]) > 0;
  }
  template <typename T>
  static T bin_probability(const T* p, double lo, double hi) {
    return qmodel_bin_probability(p[0], lo, hi);
  }
  template <typename T>
  static T pdf(const T* p, double f) {
    return qmodel_pdf(p[0], f);
  }
  template <typename T>
  static T norm(const T*) {
    return T(1.0);
  }
};

// ---- residual functors (templated for AutoDiffCostFunction) -----------------------------------

// sign(n-μ)·√(2[μ - n + n ln(n/μ)]) written as (n-μ)/√μ · √φ(t), t = (n-μ)/μ,
// φ(t) = 2[(1+t) ln(1+t) - t]/t², so that the derivative stays finite at n = μ.
template <typename T>
T deviance_residual(double n, const T& mu) {
  using std::log;
  using std::sqrt;
  if (n == 0) return -sqrt(2.0 * mu);
  const T t = (n - mu) / mu;
  T phi;
  if (std::abs(value_of(t)) < 1e-4) {
    phi = 1.0 - t / 3.0 + t * t / 6.0;
  } else {
    phi = 2.0 * ((n / mu) * log(n / mu) - t) / (t * t);
  }
  return (n - mu) / sqrt(mu) * sqrt(phi);
}

template <class M>
struct PoissonDevianceResidual {
  const ForceHistogram* h;
  template <typename T>
  bool operator()(const T* theta, T* residuals) const {
    std::array<T, M::kFull> full;
    if (!M::expand(theta, full.data())) return false;
    for (int k = 0; k < h->bins(); ++k) {
      const T mu = h->total * M::bin_probability(full.data(), h->lower(k), h->upper(k));
      if (!(value_of(mu) > 0) || !std::isfinite(value_of(mu))) return false;
      residuals[k] = deviance_residual(h->counts[k], mu);
    }
    return true;
  }
};

// The paper's fit: histogram density minus model density at the bin midpoint (finite bins).
template <class M>
struct HistogramLsqResidual {
  const ForceHistogram* h;
  template <typename T>
  bool operator()(const T* theta, T* residuals) const {
    std::array<T, M::kFull> full;
    if (!M::expand(theta, full.data())) return false;
    for (int k = 0; k + 1 < h->bins(); ++k) {
      const double w = h->upper(k) - h->lower(k);
      const double mid = 0.5 * (h->lower(k) + h->upper(k));
      residuals[k] = h->counts[k] / (h->total * w) - M::pdf(full.data(), mid);
    }
    return true;
  }
};

// Extended unbinned negative log-likelihood N∫p - Σ ln p(f_i).
template <class M>
struct ExtendedNll {
  const std::vector<double>* f;
  template <typename T>
  bool operator()(const T* theta, T* cost) const {
    using std::log;
    std::array<T, M::kFull> full;
    if (!M::expand(theta, full.data())) return false;
    T sum = static_cast<double>(f->size()) * M::norm(full.data());
    for (double x : *f) {
      const T p = M::pdf(full.data(), x);
      if (!(value_of(p) > 0)) return false;
      sum -= log(p);
    }
    cost[0] = sum;
    return true;
  }
};

// ---- one fit from one start -------------------------------------------------------------------

struct RunResult {
  std::vector<double> theta;
  double objective = 0;
  bool converged = false;
  bool ok = false;
  std::string termination;
};

template <class M>
void set_bounds(ceres::Problem& problem, double* theta, PdfModel model) {
  if (model == PdfModel::fitted) {
    problem.SetParameterLowerBound(theta, 0, 0.0);  // a >= 0
    if (M::kFree == 4) {
      problem.SetParameterLowerBound(theta, 2, 1e-12);  // c > 0
      problem.SetParameterLowerBound(theta, 3, 1e-6);   // d > 0
    }
  } else {
    problem.SetParameterLowerBound(theta, 0, 1e-3);  // C > 0
  }
}

template <class M>
ceres::CostFunction* make_cost(const ForceHistogram& h, FitMethod method) {
  if (method == FitMethod::poisson)
    return new ceres::AutoDiffCostFunction<PoissonDevianceResidual<M>, ceres::DYNAMIC, M::kFree>(
        new PoissonDevianceResidual<M>{&h}, h.bins());
  return new ceres::AutoDiffCostFunction<HistogramLsqResidual<M>, ceres::DYNAMIC, M::kFree>(
      new HistogramLsqResidual<M>{&h}, h.bins() - 1);
}

template <class M>
RunResult run_least_squares(const ForceHistogram& h, const PdfFitOptions& o,
                            std::vector<double> start) {
  RunResult r;
  r.theta = std::move(start);
  ceres::Problem problem;
  problem.AddResidualBlock(make_cost<M>(h, o.method), nullptr, r.theta.data());
  set_bounds<M>(problem, r.theta.data(), o.model);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  r.termination = ceres::TerminationTypeToString(summary.termination_type);
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  r.ok = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
  r.objective = 2 * summary.final_cost;
  return r;
}

template <class M>
RunResult run_mle(const std::vector<double>& f, const PdfFitOptions& o, std::vector<double> start) {
  RunResult r;
  r.theta = std::move(start);
  ceres::GradientProblem problem(
      new ceres::AutoDiffFirstOrderFunction<ExtendedNll<M>, M::kFree>(new ExtendedNll<M>{&f}));
  ceres::GradientProblemSolver::Options so;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-13;
  so.gradient_tolerance = 1e-10;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(so, problem, r.theta.data(), &summary);
  r.termination = ceres::TerminationTypeToString(summary.termination_type);
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  r.ok = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
  r.objective = 2 * summary.final_cost;
  return r;
}

// ---- errors -----------------------------------------------------------------------------------

struct ErrorResult {
  Eigen::MatrixXd cov_free;  // NaN where undetermined
  int rank = 0;
  double condition = 0;
  bool ok = false;
};

// Rank and condition number from the singular values of the column-scaled matrix A (Jacobian, or
// Cholesky-like square root of the Hessian); null-space directions get NaN variances.
void null_space_analysis(const Eigen::MatrixXd& A, ErrorResult& e) {
  const int n = static_cast<int>(A.cols());
  Eigen::VectorXd scale(n);
  for (int j = 0; j < n; ++j) scale[j] = A.col(j).norm() > 0 ? A.col(j).norm() : 1.0;
  const Eigen::MatrixXd As = A * scale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(As, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  e.rank = 0;
  for (int i = 0; i < s.size(); ++i)
    if (s[i] > 1e-6 * s[0]) ++e.rank;
  e.condition = s[s.size() - 1] > 0 ? s[0] / s[s.size() - 1] : std::numeric_limits<double>::infinity();
  for (int i = e.rank; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (std::abs(svd.matrixV()(j, i)) > 0.05) {
        e.cov_free.row(j).setConstant(std::nan(""));
        e.cov_free.col(j).setConstant(std::nan(""));
      }
}

template <class M>
ErrorResult least_squares_errors(const ForceHistogram& h, const PdfFitOptions& o,
                                 std::vector<double> theta) {
  ErrorResult e;
  ceres::Problem problem;
  problem.AddResidualBlock(make_cost<M>(h, o.method), nullptr, theta.data());
  ceres::CRSMatrix crs;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &crs);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) J(i, crs.cols[k]) = crs.values[k];
  const int n = M::kFree;
  e.cov_free = Eigen::MatrixXd::Constant(n, n, std::nan(""));
  // Rank first (to choose Ceres' null-space rank), then Ceres' covariance.
  ErrorResult probe;
  probe.cov_free = Eigen::MatrixXd::Zero(n, n);
  null_space_analysis(J, probe);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = n - probe.rank;
  co.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{theta.data(), theta.data()}};
  if (!covariance.Compute(blocks, &problem)) return e;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(n, n);
  covariance.GetCovarianceBlock(theta.data(), theta.data(), c.data());
  e.cov_free = c;
  null_space_analysis(J, e);
  e.ok = true;
  return e;
}

template <class M>
ErrorResult mle_errors(const std::vector<double>& f, const std::vector<double>& theta) {
  const int n = M::kFree;
  ErrorResult e;
  e.cov_free = Eigen::MatrixXd::Constant(n, n, std::nan(""));
  ceres::AutoDiffFirstOrderFunction<ExtendedNll<M>, M::kFree> fn(new ExtendedNll<M>{&f});
  // Hessian of -ln L by central differences of the autodiff gradient.
  Eigen::MatrixXd H(n, n);
  for (int j = 0; j < n; ++j) {
    const double step = 1e-4 * std::max(std::abs(theta[j]), 0.1);
    std::vector<double> tp = theta, tm = theta, gp(n), gm(n);
    tp[j] += step;
    tm[j] -= step;
    double cost;
    if (!fn.Evaluate(tp.data(), &cost, gp.data()) || !fn.Evaluate(tm.data(), &cost, gm.data()))
      return e;
    for (int i = 0; i < n; ++i) H(i, j) = (gp[i] - gm[i]) / (2 * step);
  }
  H = 0.5 * (H + H.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  if (eig.eigenvalues().minCoeff() <= 0) {
    e.rank = static_cast<int>((eig.eigenvalues().array() > 0).count());
    e.condition = std::numeric_limits<double>::infinity();
    return e;
  }
  // Square root R with RᵀR = H plays the Jacobian's role for the rank analysis.
  const Eigen::MatrixXd R = eig.eigenvalues().cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
  e.cov_free = H.inverse();
  null_space_analysis(R, e);
  e.ok = true;
  return e;
}

// Jacobian of full parameters with respect to the free ones (identity unless eliminated).
template <class M>
bool full_jacobian(const std::vector<double>& theta, std::vector<double>& full, Eigen::MatrixXd& G) {
  using JN = ceres::Jet<double, M::kFree>;
  std::array<JN, M::kFree> th;
  for (int i = 0; i < M::kFree; ++i) th[i] = JN(theta[i], i);
  std::array<JN, M::kFull> fj;
  if (!M::expand(th.data(), fj.data())) return false;
  full.resize(M::kFull);
  G.resize(M::kFull, M::kFree);
  for (int i = 0; i < M::kFull; ++i) {
    full[i] = fj[i].a;
    for (int j = 0; j < M::kFree; ++j) G(i, j) = fj[i].v[j];
  }
  return true;
}

// ---- starts -----------------------------------------------------------------------------------

template <class M>
bool feasible(const std::vector<double>& theta) {
  std::array<double, M::kFull> full;
  return M::expand(theta.data(), full.data());
}

template <class M>
std::vector<double> default_start(const std::vector<double>& f, PdfModel model) {
  if (model == PdfModel::qmodel) {
    double m2 = 0;
    for (double x : f) m2 += x * x;
    m2 /= static_cast<double>(f.size());
    const double var = m2 - 1;  // data have mean 1
    return {std::clamp(var > 0 ? 1 / var : 2.0, 0.2, 50.0)};
  }
  // Table 1's ν = 0.70 shape, normalised (mean 1, unit integral).
  const double a = 0.971913, b = 0.68069;
  if (M::kFree == 2) return {a, b};
  const auto [c, d] = normalised_c_d(a, b);
  return {a, b, c, d};
}

template <class M>
std::vector<double> perturbed(const std::vector<double>& centre, PdfModel model, Rng& rng) {
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  for (int attempt = 0; attempt < 50; ++attempt) {
    std::vector<double> t = centre;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const bool additive = model == PdfModel::fitted && i == 1;  // b may have either sign
      t[i] = additive ? t[i] + 0.3 * normal(rng) : t[i] * std::exp(0.25 * normal(rng));
    }
    if (model == PdfModel::fitted) t[0] = std::min(t[0], 1.2);
    if (feasible<M>(t)) return t;
  }
  return centre;
}

// ---- the whole fit ----------------------------------------------------------------------------

std::string fmt(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

template <class M>
RunResult run_one(const std::vector<double>& f, const ForceHistogram& h, const PdfFitOptions& o,
                  std::vector<double> start) {
  return o.method == FitMethod::mle ? run_mle<M>(f, o, std::move(start))
                                    : run_least_squares<M>(h, o, std::move(start));
}

// Fewest forces per free parameter for a trustworthy fit (see fit_with).
constexpr int kSamplesPerParameter = 50;

// Ceres logs through glog; before InitGoogleLogging glog prefixes every message with a warning
// about that, and Ceres logs as errors what the fitter reports itself as warnings (e.g. "covariance
// could not be computed"). So glog is initialised once and shows only fatal messages.
void quiet_glog() {
  static const bool done = [] {
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("granforce");
    FLAGS_logtostderr = true;
    FLAGS_minloglevel = google::GLOG_FATAL;
    return true;
  }();
  (void)done;
}

template <class M>
PdfFit fit_with(const std::vector<double>& f, const PdfFitOptions& o) {
  PdfFit fit;
  fit.options = o;
  fit.n_samples = static_cast<double>(f.size());
  fit.n_free = M::kFree;
  quiet_glog();
  if (!f.empty() && std::all_of(f.begin(), f.end(), [&](double x) { return x == f.front(); }))
    throw InputError("fit: all " + std::to_string(f.size()) + " forces are equal; there is no distribution to fit");
  const ForceHistogram h = make_force_histogram(f, o.bin_width, o.min_count);
  const int n_data = o.method == FitMethod::lsq ? h.bins() - 1 : h.bins();
  if (o.method != FitMethod::mle && n_data <= M::kFree) {
    const double f_max = *std::max_element(f.begin(), f.end());
    const double below = static_cast<double>(std::count_if(f.begin(), f.end(), [&](double x) { return x < o.bin_width; }));
    if (below >= 0.9 * static_cast<double>(f.size()))
      throw InputError("fit: one force dominates the mean (largest f* = " + fmt(f_max) + "), so " +
                       std::to_string(static_cast<long>(below)) + " of " + std::to_string(f.size()) +
                       " forces fall in the first bin; remove the outlier or check the data");
    throw InputError("fit: only " + std::to_string(n_data) + " bins for " + std::to_string(M::kFree) +
                     " parameters from " + std::to_string(f.size()) + " forces at --bin-width " + fmt(o.bin_width) +
                     " (too few samples or --bin-width too large)");
  }
  if (o.method == FitMethod::mle && static_cast<int>(f.size()) <= M::kFree)
    throw InputError("fit: too few samples for the unbinned fit");
  if (o.method == FitMethod::mle && o.model == PdfModel::qmodel &&
      std::find(f.begin(), f.end(), 0.0) != f.end())
    throw InputError("--method mle: forces equal to 0 have zero q-model density; use --method poisson");
  if (o.restarts < 1) throw InputError("--restarts: must be at least 1");

  std::vector<double> centre = o.initial.empty() ? default_start<M>(f, o.model) : o.initial;
  if (static_cast<int>(centre.size()) != M::kFree)
    throw InputError("--initial: expected " + std::to_string(M::kFree) + " values");
  if (!feasible<M>(centre)) throw InputError("--initial: the start gives a negative density");

  int best = -1;
  std::vector<RunResult> runs;
  for (int r = 0; r < o.restarts; ++r) {
    Rng rng = make_stream(o.seed, 1000 + static_cast<std::uint64_t>(r));
    std::vector<double> start = r == 0 ? centre : perturbed<M>(centre, o.model, rng);
    RunResult run = run_one<M>(f, h, o, start);
    FitRestart rec;
    rec.start = start;
    rec.end = run.theta;
    rec.objective = run.objective;
    rec.converged = run.converged && run.ok;
    rec.termination = run.termination;
    fit.restarts.push_back(rec);
    if (run.ok && (best < 0 || run.objective < runs[best].objective)) best = r;
    runs.push_back(std::move(run));
  }
  if (best < 0) throw NumericalError("fit: no start gave a finite fit (" + runs[0].termination + ")");
  const RunResult& b = runs[best];
  fit.objective = b.objective;
  fit.converged = b.converged;

  // Errors of the free parameters.
  ErrorResult err = o.method == FitMethod::mle ? mle_errors<M>(f, b.theta)
                                               : least_squares_errors<M>(h, o, b.theta);
  fit.rank = err.rank;
  fit.condition_number = err.condition;
  fit.degenerate = !err.ok || err.rank < M::kFree;
  if (!err.ok) fit.warnings.push_back("covariance could not be computed (singular information)");
  if (err.ok && err.rank < M::kFree)
    fit.warnings.push_back("parameters degenerate: rank " + std::to_string(err.rank) + " of " +
                           std::to_string(M::kFree) + ", condition number " + fmt(err.condition));

  // Degrees of freedom and error scale.
  fit.dof = n_data - M::kFree - (M::kNormalised && o.method == FitMethod::poisson ? 1 : 0);
  if (o.method == FitMethod::mle) fit.dof = static_cast<int>(f.size()) - M::kFree;
  fit.objective_per_dof = fit.objective / std::max(1, fit.dof);
  if (o.method == FitMethod::lsq) {
    fit.error_scale = std::sqrt(fit.objective_per_dof);
  } else if (o.method == FitMethod::poisson &&
             fit.objective_per_dof > 1 + 3 * std::sqrt(2.0 / std::max(1, fit.dof))) {
    fit.error_scale = std::sqrt(fit.objective_per_dof);
    fit.warnings.push_back("deviance/dof = " + fmt(fit.objective_per_dof) +
                           ": the model misfits the data; errors scaled by " + fmt(fit.error_scale));
  }
  const Eigen::MatrixXd cov_free = err.cov_free * (fit.error_scale * fit.error_scale);

  // Full parameters and their covariance.
  std::vector<double> full;
  Eigen::MatrixXd G;
  if (!full_jacobian<M>(b.theta, full, G)) throw NumericalError("fit: best parameters are invalid");
  fit.covariance = G * cov_free * G.transpose();
  const auto names = parameter_names(o.model);
  for (int i = 0; i < M::kFull; ++i) {
    FitParameter p;
    p.name = names[i];
    p.value = full[i];
    p.std_error = std::sqrt(fit.covariance(i, i));
    p.derived = M::kFree < M::kFull && i >= M::kFree;
    fit.parameters.push_back(p);
  }
  fit.correlation = fit.covariance;
  for (int i = 0; i < M::kFull; ++i)
    for (int j = 0; j < M::kFull; ++j)
      fit.correlation(i, j) = fit.covariance(i, j) / std::sqrt(fit.covariance(i, i) * fit.covariance(j, j));
  for (int i = 0; i < M::kFull; ++i)
    for (int j = i + 1; j < M::kFull; ++j)
      if (std::abs(fit.correlation(i, j)) > 0.99)
        fit.near_degenerate.push_back(names[i] + "-" + names[j] + " (rho = " +
                                      fmt(fit.correlation(i, j)) + ")");
  if (!fit.near_degenerate.empty())
    fit.warnings.push_back("near-degenerate parameter pairs (|rho| > 0.99); condition number " +
                           fmt(fit.condition_number));

  // Bounds: Ceres' covariance ignores them.
  auto on_bound = [&](double v, double bound) { return std::abs(v - bound) <= 1e-7 * (1 + std::abs(bound)); };
  if (o.model == PdfModel::fitted) {
    fit.at_bound = on_bound(b.theta[0], 0) || (M::kFree == 4 && (on_bound(b.theta[2], 1e-12) || on_bound(b.theta[3], 1e-6)));
  } else {
    fit.at_bound = on_bound(b.theta[0], 1e-3);
  }
  if (o.model == PdfModel::fitted && fitted_bracket_min(full[0], full[1]) < 1e-6)
    fit.at_bound = true;  // p touches 0: the implicit positivity bound is active
  if (fit.at_bound) fit.warnings.push_back("a parameter sits on its bound: its error is not reliable");

  // Stability over restarts. A restart that ends clearly worse (Δobjective > 4, i.e. beyond 2σ
  // in -2 ln L) is a failed search, recorded but harmless while most restarts reach the best; one
  // that ends within 4 of the best but more than 1σ away from it is a competing minimum.
  int n_converged = 0, n_at_best = 0;
  fit.stable = fit.converged;
  // Why a floor: the errors reported are asymptotic (Gaussian), and src/fit/NOTES.md's note that
  // eq. (2) fits become stable only from about 10^4 forces (tests/test_fit_coverage.cc) shows how
  // far from asymptotic small samples are. Below kSamplesPerParameter forces per free parameter a
  // fit is never called trustworthy, whatever its restarts and bootstrap say.
  if (fit.n_samples < kSamplesPerParameter * M::kFree) {
    fit.stable = false;
    fit.warnings.push_back("only " + std::to_string(f.size()) + " forces for " + std::to_string(M::kFree) +
                           " free parameters (the floor is " + std::to_string(kSamplesPerParameter) +
                           " per parameter, " + std::to_string(kSamplesPerParameter * M::kFree) + ")");
  }
  if (!fit.converged) fit.warnings.push_back("the best run did not converge (" + b.termination + ")");
  for (int r = 0; r < o.restarts; ++r) {
    const RunResult& run = runs[r];
    if (!(run.ok && run.converged)) continue;
    ++n_converged;
    const double delta = run.objective - b.objective;
    bool same_point = true;
    std::string where;
    for (int i = 0; i < M::kFree; ++i) {
      const double se = std::sqrt(cov_free(i, i));
      const double diff = std::abs(run.theta[i] - b.theta[i]);
      if (!(diff <= se) && diff > 1e-6 * (1 + std::abs(b.theta[i]))) {
        same_point = false;
        where = names[i] + " = " + fmt(run.theta[i]) + " (best " + fmt(b.theta[i]) + " +- " + fmt(se) + ")";
        break;
      }
    }
    if (delta <= 0.1 && same_point) {
      ++n_at_best;
    } else if (delta <= 4) {
      fit.stable = false;
      fit.warnings.push_back("restart " + std::to_string(r) + " reached a competing minimum (objective +" +
                             fmt(delta) + ") at " + where);
    }
  }
  if (2 * n_at_best <= n_converged || 2 * n_converged < o.restarts) {
    fit.stable = false;
    fit.warnings.push_back("only " + std::to_string(n_at_best) + " of " + std::to_string(o.restarts) +
                           " restarts reached the best minimum (" + std::to_string(n_converged) +
                           " converged)");
  }

  // Data and fitted counts per bin.
  for (int k = 0; k < h.bins(); ++k) {
    FitBin bin;
    bin.lo = h.lower(k);
    bin.hi = h.upper(k);
    bin.count = h.counts[k];
    bin.expected = h.total * M::bin_probability(full.data(), bin.lo, bin.hi);
    fit.bins.push_back(bin);
  }

  // Goodness of fit on the histogram for every method: Poisson deviance per dof.
  {
    double dev = 0;
    for (const FitBin& bin : fit.bins) {
      if (!(bin.expected > 0)) continue;
      dev += 2 * (bin.expected - bin.count +
                  (bin.count > 0 ? bin.count * std::log(bin.count / bin.expected) : 0.0));
    }
    fit.histogram_dof = h.bins() - M::kFree - (M::kNormalised ? 1 : 0);
    fit.histogram_deviance = dev;
  }

  // Parametric bootstrap: replicate data from the fit, refit from the best parameters. It gives
  // the reported bootstrap errors (--bootstrap N) and, for the binned methods, a check that the
  // asymptotic errors hold at this sample size (stability_bootstrap replicates).
  const int n_check = o.method == FitMethod::mle ? 0 : o.stability_bootstrap;
  const int n_boot = std::max(o.bootstrap, n_check);
  if (n_boot > 0) {
    std::vector<std::vector<double>> reps;  // full parameters
    std::vector<std::vector<double>> reps_free;
    for (int r = 0; r < n_boot; ++r) {
      Rng rng = make_stream(o.seed, 1000000 + static_cast<std::uint64_t>(r));
      RunResult run;
      if (o.method == FitMethod::mle) {
        std::vector<double> sample(f.size());
        const double total = M::norm(full.data());
        for (double& x : sample) {
          // Inverse CDF by bisection on the upper tail (both models' tails are decreasing).
          const double u = uniform01(rng) * total;
          double lo = 0, hi = 1;
          while (M::bin_probability(full.data(), hi, kInf) > u && hi < 1e3) hi *= 2;
          for (int i = 0; i < 60; ++i) {
            const double mid = 0.5 * (lo + hi);
            (M::bin_probability(full.data(), mid, kInf) > u ? lo : hi) = mid;
          }
          x = 0.5 * (lo + hi);
        }
        run = run_mle<M>(sample, o, b.theta);
      } else {
        ForceHistogram hb = h;
        for (int k = 0; k < h.bins(); ++k) {
          const double mu = fit.bins[k].expected;
          hb.counts[k] = mu > 0 ? static_cast<double>(
                                      boost::random::poisson_distribution<long, double>(mu)(rng))
                                : 0.0;
        }
        run = run_least_squares<M>(hb, o, b.theta);
      }
      if (!run.ok) continue;
      std::vector<double> full_r;
      Eigen::MatrixXd Gr;
      if (!full_jacobian<M>(run.theta, full_r, Gr)) continue;
      reps.push_back(full_r);
      reps_free.push_back(run.theta);
    }
    auto mean_sd = [](const std::vector<std::vector<double>>& v, int i) {
      double mean = 0, var = 0;
      for (const auto& x : v) mean += x[i];
      mean /= static_cast<double>(v.size());
      for (const auto& x : v) var += (x[i] - mean) * (x[i] - mean);
      return std::pair{mean, std::sqrt(var / static_cast<double>(v.size() - 1))};
    };
    const int n_ok = static_cast<int>(reps.size());
    if (o.bootstrap > 0 && n_ok >= 2)
      for (int i = 0; i < M::kFull; ++i) fit.parameters[i].bootstrap_error = mean_sd(reps, i).second;
    if (n_ok < n_boot) {
      fit.warnings.push_back(std::to_string(n_boot - n_ok) + " of " + std::to_string(n_boot) +
                             " bootstrap refits failed");
      // The same 90 % rule as the stability check below: errors from the refits that survived
      // describe only the easy replicates, so more failures make the fit untrustworthy.
      if (n_ok * 10 < n_boot * 9) fit.stable = false;
    }
    if (n_check > 0) {
      // 20 replicates estimate a spread to ±16 % and a mean to ±0.22σ: a factor 2 in the spread
      // or a 1σ shift of the mean is far outside that, so this check fails only where the
      // asymptotic (Gaussian) errors do not describe the estimator.
      bool ok = n_ok * 10 >= n_check * 9;
      if (!ok) {
        fit.warnings.push_back("bootstrap check: refits fail on data like these");
      }
      for (int i = 0; ok && i < M::kFree; ++i) {
        const auto [mean, sd] = mean_sd(reps_free, i);
        // Replicates come from the model itself, so they test the unscaled ML errors (poisson);
        // lsq errors only exist scaled by the residual variance.
        const double se = std::sqrt(o.method == FitMethod::lsq ? cov_free(i, i) : err.cov_free(i, i));
        const bool spread_ok = sd <= 2 * se && sd >= 0.5 * se;
        const bool bias_ok = std::abs(mean - b.theta[i]) <= se;
        if (!spread_ok || !bias_ok) {
          ok = false;
          fit.warnings.push_back("bootstrap check: " + names[i] + " = " + fmt(b.theta[i]) +
                                 " +- " + fmt(se) + " but refits of data drawn from the fit give " +
                                 fmt(mean) + " +- " + fmt(sd) +
                                 ": the asymptotic errors do not hold at this sample size");
        }
      }
      fit.bootstrap_check_passed = ok;
      if (!ok) fit.stable = false;
    }
  }
  return fit;
}

}  // namespace

PdfFit fit_force_pdf(const std::vector<double>& f_star, const PdfFitOptions& options) {
  if (options.model == PdfModel::qmodel) {
    if (options.eliminate) throw InputError("--eliminate: only for --model fitted");
    return fit_with<QModel>(f_star, options);
  }
  return options.eliminate ? fit_with<FittedEliminated>(f_star, options)
                           : fit_with<Fitted4>(f_star, options);
}

// ---- plain evaluation -------------------------------------------------------------------------

namespace {
void check_size(PdfModel m, const std::vector<double>& p) {
  if (p.size() != (m == PdfModel::fitted ? 4u : 1u))
    throw InputError(to_string(m) + ": wrong number of parameters");
}
}  // namespace

double model_pdf(PdfModel m, const std::vector<double>& p, double f) {
  check_size(m, p);
  return m == PdfModel::fitted ? Fitted4::pdf(p.data(), f) : QModel::pdf(p.data(), f);
}
double model_bin_probability(PdfModel m, const std::vector<double>& p, double lo, double hi) {
  check_size(m, p);
  return m == PdfModel::fitted ? Fitted4::bin_probability(p.data(), lo, hi)
                               : QModel::bin_probability(p.data(), lo, hi);
}
double model_norm(PdfModel m, const std::vector<double>& p) {
  check_size(m, p);
  return m == PdfModel::fitted ? Fitted4::norm(p.data()) : 1.0;
}
double model_mean(PdfModel m, const std::vector<double>& p) {
  check_size(m, p);
  if (m == PdfModel::qmodel) return 1.0;
  return fitted_first_moment_over_c(p[0], p[1], p[3]) / fitted_norm_over_c(p[0], p[1], p[3]);
}

std::pair<double, double> normalised_c_d(double a, double b) {
  if (!(fitted_bracket_min(a, b) >= 0))
    throw NumericalError("normalised (c, d): p < 0 for a = " + fmt(a) + ", b = " + fmt(b));
  const double d = solve_d_for_unit_mean(a, b);
  if (!std::isfinite(d)) throw NumericalError("normalised (c, d): no d with mean 1");
  return {1 / fitted_norm_over_c(a, b, d), d};
}

}  // namespace granforce::fit
