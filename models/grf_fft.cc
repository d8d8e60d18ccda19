#include "models/grf_fft.h"

#include <fftw3.h>

#include <algorithm>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_01.hpp>
#include <cmath>
#include <mutex>
#include <numbers>
#include <sstream>

#include "src/errors.h"

namespace granforce {

// Cell of p and its bilinear weights for nodes (i,j), (i+1,j), (i,j+1), (i+1,j+1).
struct Stencil {
  int i, j;
  double w[4];
  int di[4] = {0, 1, 0, 1}, dj[4] = {0, 0, 1, 1};
};

namespace {

// Smallest n' >= n of the form 2^a 3^b 5^c 7^d (FFTW is fastest there).
int good_fft_size(long n) {
  for (long m = std::max(2L, n);; ++m) {
    long r = m;
    for (long p : {2L, 3L, 5L, 7L})
      while (r % p == 0) r /= p;
    if (r == 1) return static_cast<int>(m);
  }
}

struct FftwComplex {
  explicit FftwComplex(size_t n) : p(fftw_alloc_complex(n)) {
    if (!p) throw NumericalError("FFT GRF: cannot allocate the FFT grid");
  }
  ~FftwComplex() { fftw_free(p); }
  FftwComplex(const FftwComplex&) = delete;
  FftwComplex& operator=(const FftwComplex&) = delete;
  fftw_complex* p;
};

// Why a lock: only fftw_execute is thread-safe; FFTW's planner and plan destruction share global
// state (FFTW manual, "Thread safety"). Ensembles draw fast GRFs from several OpenMP threads at
// once (src/cell_statistics.h ensemble_exponents), so every planner call goes through this mutex.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}
template <class Make>
fftw_plan planned(Make&& make) {
  std::lock_guard<std::mutex> lock(planner_mutex());
  return make();
}
void destroy(fftw_plan plan) {
  std::lock_guard<std::mutex> lock(planner_mutex());
  fftw_destroy_plan(plan);
}

// The bilinear weights of a point at fractions (tx, ty) of its cell.
void set_weights(Stencil& s, double tx, double ty) {
  s.w[0] = (1 - tx) * (1 - ty);
  s.w[1] = tx * (1 - ty);
  s.w[2] = (1 - tx) * ty;
  s.w[3] = tx * ty;
}

// On a periodic torus of nx × ny nodes (spacings hx, hy): the cell of the wrapped point; node
// i + 1 of the last cell is node 0 (node() wraps it).
Stencil periodic_stencil(double x, double y, double hx, double hy, int nx, int ny) {
  Stencil s{};
  const double u = x / hx - nx * std::floor(x / hx / nx), v = y / hy - ny * std::floor(y / hy / ny);
  s.i = std::clamp(static_cast<int>(std::floor(u)), 0, nx - 1);
  s.j = std::clamp(static_cast<int>(std::floor(v)), 0, ny - 1);
  set_weights(s, std::clamp(u - s.i, 0.0, 1.0), std::clamp(v - s.j, 0.0, 1.0));
  return s;
}

Stencil stencil(double x, double y, double h, int nx, int ny) {
  Stencil s{};
  s.i = std::clamp(static_cast<int>(std::floor(x / h)), 0, nx - 2);
  s.j = std::clamp(static_cast<int>(std::floor(y / h)), 0, ny - 2);
  set_weights(s, std::clamp(x / h - s.i, 0.0, 1.0), std::clamp(y / h - s.j, 0.0, 1.0));
  return s;
}

}  // namespace

FftGrf::FftGrf(const WallGeometry& wall, const Eigen::Matrix2Xd& points, const IsotropicCovariance& cov,
               const FftGrfOptions& opt)
    : cov_(&cov), points_(points), periodic_(wall.periodic), wall_(wall) {
  const double res = cov.resolution_length();
  h_ = opt.spacing > 0 ? opt.spacing : res / 8.0;
  hy_ = h_;
  if (!std::isfinite(h_) || h_ > res / 2.0) {
    std::ostringstream s;
    s << "--grid-spacing: h = " << h_ << " is too coarse for covariance " << cov.name() << " (needs h <= " << res / 2.0
      << ", half its correlation length)";
    throw InputError(s.str());
  }
  if (!(wall.lx > 0 && wall.ly > 0)) throw InputError("FFT GRF: wall needs lx, ly > 0");
  if (periodic_) {  // the torus is the period: node counts first, then the spacings that tile it
    mx_ = nx_ = good_fft_size(static_cast<long>(std::ceil(wall.lx / h_)));
    my_ = ny_ = good_fft_size(static_cast<long>(std::ceil(wall.ly / h_)));
    h_ = wall.lx / mx_;
    hy_ = wall.ly / my_;
  } else {
    nx_ = static_cast<int>(std::ceil(wall.lx / h_)) + 1;
    ny_ = static_cast<int>(std::ceil(wall.ly / h_)) + 1;
    const long pad = static_cast<long>(std::ceil(cov.range() / h_)) + 1;
    const long min_x = opt.exact_embedding ? std::max(2L * (nx_ - 1), nx_ - 1 + pad) : nx_ - 1 + pad;
    const long min_y = opt.exact_embedding ? std::max(2L * (ny_ - 1), ny_ - 1 + pad) : ny_ - 1 + pad;
    mx_ = good_fft_size(min_x);
    my_ = good_fft_size(min_y);
  }

  const double c0 = cov(0.0);
  for (int attempt = 0;; ++attempt) {
    const long m = static_cast<long>(mx_) * my_;
    if (m > opt.max_grid_nodes) {
      std::ostringstream s;
      s << "--grid-spacing: the padded FFT torus " << mx_ << " x " << my_ << " for covariance " << cov.name()
        << " exceeds " << opt.max_grid_nodes << " nodes; use a coarser spacing";
      throw InputError(s.str());
    }
    // Torus covariance (even in each coordinate), then λ = DFT of it (real by symmetry).
    const int myh = my_ / 2 + 1;
    std::vector<double> base(static_cast<size_t>(m));
    for (int i = 0; i <= mx_ / 2; ++i)  // one quadrant, mirrored
      for (int j = 0; j <= my_ / 2; ++j) {
        const double v = (i == 0 && j == 0) ? cov(0.0) - cov.nugget()
                         : periodic_        ? cov(std::hypot(h_ * i, hy_ * j))
                                            : cov(h_ * std::hypot(double(i), double(j)));
        for (int a : {i, (mx_ - i) % mx_})
          for (int b : {j, (my_ - j) % my_}) base[static_cast<size_t>(a) * my_ + b] = v;
      }
    FftwComplex spec(static_cast<size_t>(mx_) * myh);
    fftw_plan plan = planned([&] { return fftw_plan_dft_r2c_2d(mx_, my_, base.data(), spec.p, FFTW_ESTIMATE); });
    fftw_execute(plan);
    destroy(plan);
    double pos = 0, neg = 0;
    sqrt_lambda_.assign(static_cast<size_t>(m), 0.0);
    for (int i = 0; i < mx_; ++i)
      for (int j = 0; j < my_; ++j) {
        const double lambda = spec.p[static_cast<size_t>(i) * myh + std::min(j, my_ - j)][0];
        if (lambda >= 0) {
          pos += lambda;
          sqrt_lambda_[static_cast<size_t>(i) * my_ + j] = std::sqrt(lambda / static_cast<double>(m));
        } else {
          neg -= lambda;
        }
      }
    if (!(pos > 0) || !std::isfinite(pos + neg))
      throw NumericalError("covariance " + cov.name() + ": circulant embedding has no positive spectrum");
    negative_fraction_ = neg / pos;
    clip_bound_ = neg / static_cast<double>(m);
    if (negative_fraction_ <= opt.max_negative_fraction) break;
    if (periodic_) {
      std::ostringstream s;
      s << "covariance " << cov.name() << " is not positive definite on the wall's period " << wall.lx << " x "
        << wall.ly << " (torus " << mx_ << " x " << my_ << "): negative eigenvalue mass " << negative_fraction_
        << " of the positive, limit " << opt.max_negative_fraction;
      throw NumericalError(s.str());
    }
    if (attempt < opt.max_doublings) {
      mx_ = good_fft_size(2L * mx_);
      my_ = good_fft_size(2L * my_);
      continue;
    }
    std::ostringstream s;
    s << "covariance " << cov.name() << " is not positive definite on the FFT grid: negative "
      << "eigenvalue mass " << negative_fraction_ << " of the positive (torus " << mx_ << " x " << my_ << ", limit "
      << opt.max_negative_fraction << ")";
    throw NumericalError(s.str());
  }

  // Per-point variance deficit of the interpolation, filled by independent nugget noise.
  const Eigen::Index n = points.cols();
  nugget_sd_.resize(n);
  // Var_interp = Σ_ab w_a w_b C(|g_a - g_b|): node pairs are equal, edge or diagonal neighbours.
  // A periodic torus has two spacings, so x and y edges are summed apart; a wall with edges keeps
  // the one-spacing form, whose rounding its outputs' bytes were made with.
  const double c1 = cov(h_), c2 = cov(std::sqrt(2.0) * h_);
  const double cx = cov(h_), cy = cov(hy_), cd = cov(std::hypot(h_, hy_));
  for (Eigen::Index p = 0; p < n; ++p) {
    const Stencil s = cell(points(0, p), points(1, p));
    const double* w = s.w;
    const double var = periodic_ ? (c0 - cov.nugget()) * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2] + w[3] * w[3]) +
                                       2 * cx * (w[0] * w[1] + w[2] * w[3]) + 2 * cy * (w[0] * w[2] + w[1] * w[3]) +
                                       2 * cd * (w[0] * w[3] + w[1] * w[2])
                                 : (c0 - cov.nugget()) * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2] + w[3] * w[3]) +
                                       2 * c1 * (w[0] * w[1] + w[0] * w[2] + w[1] * w[3] + w[2] * w[3]) +
                                       2 * c2 * (w[0] * w[3] + w[1] * w[2]);
    nugget_sd_[p] = std::sqrt(std::max(0.0, c0 - var));
  }
  const bool wraps = !periodic_ && (mx_ < 2L * (nx_ - 1) || my_ < 2L * (ny_ - 1));
  wrap_bound_ = wraps ? 1e-3 * c0 : 0.0;
  stated_error_ = probe_error() + clip_bound_ + wrap_bound_;
}

Stencil FftGrf::cell(double x, double y) const {
  return periodic_ ? periodic_stencil(x, y, h_, hy_, nx_, ny_) : stencil(x, y, h_, nx_, ny_);
}

size_t FftGrf::node(const Stencil& s, int a) const {
  int i = s.i + s.di[a], j = s.j + s.dj[a];
  if (periodic_) {
    if (i == nx_) i = 0;
    if (j == ny_) j = 0;
  }
  return static_cast<size_t>(i) * ny_ + j;
}

double FftGrf::interpolated_covariance(const Eigen::Vector2d& p, const Eigen::Vector2d& q) const {
  if (p == q) return (*cov_)(0.0);  // the nugget makes the variance exact
  const Stencil sp = cell(p.x(), p.y()), sq = cell(q.x(), q.y());
  double c = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      double dx = (sp.i + sp.di[a]) - (sq.i + sq.di[b]), dy = (sp.j + sp.dj[a]) - (sq.j + sq.dj[b]);
      if (periodic_) {  // node lags minimum-image on the torus
        dx -= mx_ * std::round(dx / mx_);
        dy -= my_ * std::round(dy / my_);
      }
      const double lag = periodic_ ? std::hypot(h_ * dx, hy_ * dy) : h_ * std::hypot(dx, dy);
      c += sp.w[a] * sq.w[b] * (dx == 0 && dy == 0 ? (*cov_)(0.0) - cov_->nugget() : (*cov_)(lag));
    }
  return c;
}

double FftGrf::probe_error() const {
  Rng rng = make_stream(0xfa57, 2);
  const double ell = cov_->resolution_length();
  const double lags[] = {0.25 * h_, 0.5 * h_, h_, 2 * h_, 3 * h_, 0.5 * ell, ell, 2 * ell, 3 * ell};
  const double ex = periodic_ ? wall_.lx : h_ * (nx_ - 1), ey = periodic_ ? wall_.ly : h_ * (ny_ - 1);
  double worst = 0;
  for (double lag : lags)
    for (int k = 0; k < 32; ++k) {
      const double angle = 2 * std::numbers::pi * uniform01(rng);
      const Eigen::Vector2d d(lag * std::cos(angle), lag * std::sin(angle));
      // Base point anywhere such that both ends stay on the grid (if the wall is large enough);
      // on a periodic torus anywhere at all, the lag measured minimum-image.
      Eigen::Vector2d p(uniform01(rng) * ex, uniform01(rng) * ey);
      Eigen::Vector2d q = p + d;
      if (periodic_) {
        worst = std::max(worst, std::abs(interpolated_covariance(p, q) - (*cov_)(wall_.separation(p, q).norm())));
        continue;
      }
      if (q.x() < 0 || q.x() > ex || q.y() < 0 || q.y() > ey) {
        q = p - d;
        if (q.x() < 0 || q.x() > ex || q.y() < 0 || q.y() > ey) continue;
      }
      worst = std::max(worst, std::abs(interpolated_covariance(p, q) - (*cov_)(lag)));
    }
  return worst;
}

void FftGrf::synthesize(Rng& rng, std::vector<double>& re, std::vector<double>& im) const {
  const size_t m = static_cast<size_t>(mx_) * my_;
  FftwComplex buf(m);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  for (size_t k = 0; k < m; ++k) {
    const double a = normal(rng), b = normal(rng);
    buf.p[k][0] = sqrt_lambda_[k] * a;
    buf.p[k][1] = sqrt_lambda_[k] * b;
  }
  fftw_plan plan = planned([&] { return fftw_plan_dft_2d(mx_, my_, buf.p, buf.p, FFTW_FORWARD, FFTW_ESTIMATE); });
  fftw_execute(plan);
  destroy(plan);
  re.resize(static_cast<size_t>(nx_) * ny_);
  im.resize(re.size());
  for (int i = 0; i < nx_; ++i)
    for (int j = 0; j < ny_; ++j) {
      const size_t g = static_cast<size_t>(i) * ny_ + j, t = static_cast<size_t>(i) * my_ + j;
      re[g] = buf.p[t][0];
      im[g] = buf.p[t][1];
    }
}

void FftGrf::interpolate(const std::vector<double>& grid, const Eigen::VectorXd& nugget, Eigen::VectorXd& out) const {
  const Eigen::Index n = points_.cols();
  out.resize(n);
  for (Eigen::Index p = 0; p < n; ++p) {
    const Stencil s = cell(points_(0, p), points_(1, p));
    double v = 0;
    for (int a = 0; a < 4; ++a) v += s.w[a] * grid[node(s, a)];
    out[p] = v + nugget_sd_[p] * nugget[p];
  }
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> FftGrf::sample_pair(Rng& rng) const {
  std::vector<double> re, im;
  synthesize(rng, re, im);
  const Eigen::Index n = points_.cols();
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd n1(n), n2(n);
  for (Eigen::Index p = 0; p < n; ++p) {
    n1[p] = normal(rng);
    n2[p] = normal(rng);
  }
  std::pair<Eigen::VectorXd, Eigen::VectorXd> out;
  interpolate(re, n1, out.first);
  interpolate(im, n2, out.second);
  return out;
}

// One real field from a half spectrum (FFTW's complex-to-real transform): ξ(k) complex normal with
// E|ξ|² = 1 (each part variance 1/2), ξ(-k) = conj ξ(k) implied by the transform, and ξ real N(0, 1)
// where k = -k. Then Y(x) = Σ_k √(λ_k/M) ξ(k) e^{2πi k·x/M} is real with covariance
// Σ_k (λ_k/M) e^{2πi k·(x-y)/M} = c(x - y), the pair's covariance, at half the normals and half
// the transform. In the columns k_y = 0 and k_y = my/2 (my even) both k and -k are stored, so the
// symmetry is written there explicitly.
namespace {
// Why per-thread scratch: on a 10⁶-particle cube's wall the torus is 4725², and its spectrum,
// field and grid (180 MB each) were allocated afresh for every realisation; in H4 on those six
// walls the page faults took 842 of the run's 2286 CPU-s. Each thread keeps its largest buffers
// and reuses them (the plans are still made per call, on these arrays, with FFTW_ESTIMATE, which
// does not touch them).
//
// Why the transform is in place (session 18): the field is written over its half spectrum (rows
// of 2 (my/2 + 1) doubles), so no field buffer is kept beside it. FFTW's ESTIMATE plan is the
// same apart from its buffering, and H4 --scale gave the same bytes; its peak resident set fell
// from 2.70 to 2.18 GB, and its analysis on cached packings took 205.6 s against 208.4 s.
struct RealScratch {
  fftw_complex* spectrum = nullptr;
  size_t spectrum_size = 0;
  std::vector<double> grid;
  RealScratch() = default;
  RealScratch(const RealScratch&) = delete;
  RealScratch& operator=(const RealScratch&) = delete;
  ~RealScratch() { fftw_free(spectrum); }
  void reserve(size_t spectrum_n) {
    if (spectrum_n > spectrum_size) {
      fftw_free(spectrum);
      spectrum = fftw_alloc_complex(spectrum_n);
      spectrum_size = spectrum ? spectrum_n : 0;
    }
    if (!spectrum) throw NumericalError("FFT GRF: cannot allocate the FFT grid");
  }
};
RealScratch& real_scratch() {
  thread_local RealScratch s;
  return s;
}
}  // namespace

void FftGrf::synthesize_real(Rng& rng, std::vector<double>& grid) const {
  const int hy = my_ / 2 + 1;
  const size_t half = static_cast<size_t>(mx_) * static_cast<size_t>(hy);
  RealScratch& scratch = real_scratch();
  scratch.reserve(half);
  fftw_complex* const spectrum = scratch.spectrum;
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  const double r2 = std::sqrt(0.5);
  auto at = [&](int i, int j) -> fftw_complex& { return spectrum[static_cast<size_t>(i) * hy + j]; };
  auto sl = [&](int i, int j) { return sqrt_lambda_[static_cast<size_t>(i) * my_ + j]; };
  for (int i = 0; i < mx_; ++i)
    for (int j = 0; j < hy; ++j) {
      const bool self_column = j == 0 || 2 * j == my_;
      if (self_column) {
        const int ci = (mx_ - i) % mx_;  // the conjugate's row in this column
        if (ci < i) continue;            // written with its partner
        if (ci == i) {
          at(i, j)[0] = sl(i, j) * normal(rng);
          at(i, j)[1] = 0;
          continue;
        }
        const double a = r2 * normal(rng), b = r2 * normal(rng);
        at(i, j)[0] = sl(i, j) * a;
        at(i, j)[1] = sl(i, j) * b;
        at(ci, j)[0] = sl(ci, j) * a;
        at(ci, j)[1] = -sl(ci, j) * b;
        continue;
      }
      const double a = r2 * normal(rng), b = r2 * normal(rng);
      at(i, j)[0] = sl(i, j) * a;
      at(i, j)[1] = sl(i, j) * b;
    }
  // In place: row i of the field is out[i * 2 hy .. i * 2 hy + my).
  double* const out = reinterpret_cast<double*>(spectrum);
  fftw_plan plan =
      planned([&] { return fftw_plan_dft_c2r_2d(mx_, my_, spectrum, out, FFTW_ESTIMATE | FFTW_DESTROY_INPUT); });
  fftw_execute(plan);
  destroy(plan);
  grid.resize(static_cast<size_t>(nx_) * ny_);
  const size_t stride = 2 * static_cast<size_t>(hy);
  for (int i = 0; i < nx_; ++i)
    for (int j = 0; j < ny_; ++j) grid[static_cast<size_t>(i) * ny_ + j] = out[static_cast<size_t>(i) * stride + j];
}

Eigen::VectorXd FftGrf::sample(Rng& rng) const {
  std::vector<double>& grid = real_scratch().grid;
  synthesize_real(rng, grid);
  const Eigen::Index n = points_.cols();
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd nugget(n);
  for (Eigen::Index p = 0; p < n; ++p) nugget[p] = normal(rng);
  Eigen::VectorXd out;
  interpolate(grid, nugget, out);
  return out;
}

}  // namespace granforce
