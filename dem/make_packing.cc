#include "dem/make_packing.h"

#include <omp.h>

#include <boost/random/uniform_real_distribution.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "dem/engine.h"
#include "dem/integrators.h"
#include "dem/output.h"
#include "src/errors.h"
#include "src/rng.h"

namespace granforce::dem {

double Packing::volume_fraction() const {
  double v = 0;
  for (Eigen::Index i = 0; i < radii.size(); ++i) v += radii[i] * radii[i] * radii[i];
  return 4.0 / 3.0 * M_PI * v / box.volume();
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt_g(double v, int digits = 4) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// Calls f(Law{}, params) with the law named by s.
template <class F>
auto with_law(const LawSpec& s, F&& f) {
  if (s.law == "lsd") return f(LinearSpringDashpot{}, LinearSpringDashpot::Params{s.k, s.gamma});
  if (s.law == "hertz") return f(Hertz{}, Hertz::Params{s.k, s.gamma, s.delta_ref});
  if (s.law == "hysteretic") return f(Hysteretic{}, Hysteretic::Params{s.k, s.k2, s.gamma});
  throw InputError("--law: unknown contact law '" + s.law + "' (lsd, hertz, hysteretic)");
}

double sphere_mass(double r, double density) { return density * 4.0 / 3.0 * M_PI * r * r * r; }

// Per-thread partial sums combined in thread order: deterministic for a fixed thread count.
class Reducer {
 public:
  explicit Reducer(int threads) : threads_(threads), buf_(static_cast<std::size_t>(threads) * kStride) {}
  // body(i, acc) adds into acc[0..K); returns the K sums.
  template <int K, class Body>
  std::array<double, K> sum(int n, Body&& body) {
    static_assert(K <= kStride);
#pragma omp parallel num_threads(threads_)
    {
      double acc[K] = {};
#pragma omp for schedule(static)
      for (int i = 0; i < n; ++i) body(i, acc);
      double* out = &buf_[static_cast<std::size_t>(omp_get_thread_num()) * kStride];
      for (int q = 0; q < K; ++q) out[q] = acc[q];
    }
    std::array<double, K> s{};
    for (int t = 0; t < threads_; ++t)
      for (int q = 0; q < K; ++q) s[q] += buf_[static_cast<std::size_t>(t) * kStride + q];
    return s;
  }

 private:
  static constexpr int kStride = 8;
  int threads_;
  std::vector<double> buf_;
};

// ---- static-state analysis on a live engine (history laws keep their history) ----

template <class Law>
struct Analysis {
  DemStats stats;
  std::vector<BulkContact> contacts;          // by slot, converted to ids by the caller
  std::array<std::vector<long>, 6> wall_slot;  // per wall: slots touching it
  std::array<std::vector<double>, 6> wall_f;
};

template <class Law>
Analysis<Law> analyse(Engine<Law>& e) {
  Analysis<Law> a;
  e.template compute_forces<false>();
  const int n = e.size();
  const auto& ids = e.ids();
  struct Pair {
    int i, j;
    double f, d;
  };
  std::vector<Pair> pairs;
  e.for_each_contact([&](int i, int j, double d, double /*delta*/, double f) { pairs.push_back({i, j, f, d}); });
  struct WallC {
    int i, w;
    double f;
  };
  std::vector<WallC> wcs;
  e.for_each_wall_contact([&](int i, int w, double /*delta*/, double f) { wcs.push_back({i, w, f}); });

  // Rattlers: fewer than d + 1 = 4 contacts, removed iteratively (a removed rattler no longer
  // supports its partners).
  std::vector<int> z(static_cast<std::size_t>(n), 0);
  std::vector<char> rattler(static_cast<std::size_t>(n), 0);
  for (const auto& p : pairs) {
    ++z[p.i];
    ++z[p.j];
  }
  for (const auto& w : wcs) ++z[w.i];
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < n; ++i)
      if (!rattler[i] && z[i] < 4) {
        rattler[i] = 1;
        changed = true;
      }
    if (!changed) break;
    std::fill(z.begin(), z.end(), 0);
    for (const auto& p : pairs)
      if (!rattler[p.i] && !rattler[p.j]) {
        ++z[p.i];
        ++z[p.j];
      }
    for (const auto& w : wcs)
      if (!rattler[w.i]) ++z[w.i];
  }
  DemStats& s = a.stats;
  long nonr = 0, zsum = 0, nf = 0;
  double fsum = 0;
  for (int i = 0; i < n; ++i)
    if (!rattler[i]) {
      ++nonr;
      zsum += z[i];
    }
  for (const auto& p : pairs)
    if (!rattler[p.i] && !rattler[p.j]) {
      fsum += p.f;
      ++nf;
    }
  for (const auto& w : wcs)
    if (!rattler[w.i]) {
      fsum += w.f;
      ++nf;
    }
  s.particles = n;
  s.rattlers = n - nonr;
  s.mean_coordination = nonr > 0 ? static_cast<double>(zsum) / static_cast<double>(nonr) : 0.0;
  s.mean_contact_force = nf > 0 ? fsum / static_cast<double>(nf) : 0.0;
  double maxf = 0;
  for (int i = 0; i < n; ++i)
    if (!rattler[i]) {
      const double f = std::sqrt(e.fx()[i] * e.fx()[i] + e.fy()[i] * e.fy()[i] + e.fz()[i] * e.fz()[i]);
      maxf = std::max(maxf, f);
    }
  s.force_balance_residual = s.mean_contact_force > 0 ? maxf / s.mean_contact_force : INFINITY;
  s.bulk_contacts = static_cast<long>(pairs.size());
  double virial = 0;
  for (const auto& p : pairs) virial += p.f * p.d;
  const Box& box = e.box();
  s.bulk_pressure = virial / (3.0 * box.volume());
  const Eigen::Vector3d L = box.lengths();
  for (int w = 0; w < 6; ++w) {
    WallLoad& wl = s.walls[w];
    wl.name = kWallNames[w];
    const int ax = w / 2;
    wl.area = L[(ax + 1) % 3] * L[(ax + 2) % 3];
  }
  for (const auto& w : wcs) {
    s.walls[w.w].force += w.f;
    ++s.walls[w.w].contacts;
    a.wall_slot[w.w].push_back(w.i);
    a.wall_f[w.w].push_back(w.f);
  }
  for (auto& wl : s.walls) wl.pressure = wl.force / wl.area;
  double vol = 0, rmin = INFINITY;
  for (int i = 0; i < n; ++i) {
    vol += e.radius()[i] * e.radius()[i] * e.radius()[i];
    rmin = std::min(rmin, e.radius()[i]);
  }
  s.volume_fraction = 4.0 / 3.0 * M_PI * vol / box.volume();
  s.epot = e.epot();
  s.max_overlap_over_rmin = e.max_overlap() / rmin;
  a.contacts.reserve(pairs.size());
  for (const auto& p : pairs) {
    BulkContact c;
    // Normal from j to i; the contact point halfway through the overlap region.
    const Eigen::Vector3d xi(e.x()[p.i], e.y()[p.i], e.z()[p.i]);
    const Eigen::Vector3d xj(e.x()[p.j], e.y()[p.j], e.z()[p.j]);
    Eigen::Vector3d nrm = (xi - xj) / p.d;
    const double ri = e.radius()[p.i], rj = e.radius()[p.j];
    const double delta = ri + rj - p.d;
    long ii = ids[p.i], jj = ids[p.j];
    c.point = xj + nrm * (rj - 0.5 * delta);
    if (ii > jj) {
      std::swap(ii, jj);
      nrm = -nrm;
    }
    c.i = ii;
    c.j = jj;
    c.normal = nrm;
    c.force = p.f;
    c.overlap = delta;
    a.contacts.push_back(c);
  }
  std::sort(a.contacts.begin(), a.contacts.end(),
            [](const BulkContact& u, const BulkContact& v) { return u.i != v.i ? u.i < v.i : u.j < v.j; });
  s.neighbour_rebuilds = e.rebuilds();
  return a;
}

template <class Law>
Packing to_packing(Engine<Law>& e, const Packing& like) {
  Packing p = like;
  const int n = e.size();
  for (int s = 0; s < n; ++s) {
    const long i = e.ids()[s];
    p.positions.col(i) << e.x()[s], e.y()[s], e.z()[s];
    p.velocities.col(i) << e.vx()[s], e.vy()[s], e.vz()[s];
    p.radii[i] = e.radius()[s];
  }
  p.box = e.box();
  return p;
}

template <class Law>
std::array<WallForceField, 6> fields_from(const Analysis<Law>& a, Engine<Law>& e, const std::string& source,
                                          std::uint64_t seed, const std::map<std::string, std::string>& params,
                                          double r_max) {
  std::array<WallForceField, 6> out;
  const Box& box = e.box();
  const Eigen::Vector3d L = box.lengths();
  for (int w = 0; w < 6; ++w) {
    const int ax = w / 2, a1 = (ax + 1) % 3, a2 = (ax + 2) % 3;
    // Wall coordinates: (first, second) = the two other axes in x, y, z order.
    const int u = std::min(a1, a2), v = std::max(a1, a2);
    // Contacts in particle-id order, so the file does not depend on the internal slot order.
    std::vector<std::size_t> idx(a.wall_slot[w].size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(),
              [&](std::size_t p, std::size_t q) { return e.ids()[a.wall_slot[w][p]] < e.ids()[a.wall_slot[w][q]]; });
    WallForceField& f = out[w];
    f.wall = {L[u], L[v], r_max};
    const auto m = static_cast<Eigen::Index>(idx.size());
    f.positions.resize(2, m);
    f.forces.resize(m);
    f.radii.resize(m);
    for (Eigen::Index k = 0; k < m; ++k) {
      const long s = a.wall_slot[w][idx[k]];
      const double c[3] = {e.x()[s] - box.lo.x(), e.y()[s] - box.lo.y(), e.z()[s] - box.lo.z()};
      f.positions(0, k) = std::clamp(c[u], 0.0, L[u]);
      f.positions(1, k) = std::clamp(c[v], 0.0, L[v]);
      f.forces[k] = std::max(0.0, a.wall_f[w][idx[k]]);
      f.radii[k] = e.radius()[s];
    }
    f.provenance.source = source;
    f.provenance.seed = seed;
    f.provenance.parameters = params;
    f.provenance.parameters["wall"] = kWallNames[w];
    f.provenance.parameters["wall_axes"] = std::string(1, "xyz"[u]) + std::string(1, "xyz"[v]);
  }
  return out;
}

std::map<std::string, std::string> packing_parameters(const Packing& p, double nu) {
  std::map<std::string, std::string> m;
  m["law"] = p.law.law;
  m["k"] = fmt_g(p.law.k, 17);
  if (p.law.law == "hysteretic") m["k2"] = fmt_g(p.law.k2, 17);
  m["gamma"] = fmt_g(p.law.gamma, 17);
  m["N"] = std::to_string(p.size());
  m["volume_fraction"] = fmt_g(nu, 17);
  double rmin = p.radii.minCoeff(), rmax = p.radii.maxCoeff();
  m["r_min_sample"] = fmt_g(rmin, 17);
  m["r_max_sample"] = fmt_g(rmax, 17);
  m["box"] = fmt_g(p.box.lo.x(), 17) + " " + fmt_g(p.box.hi.x(), 17) + " " + fmt_g(p.box.lo.y(), 17) + " " +
             fmt_g(p.box.hi.y(), 17) + " " + fmt_g(p.box.lo.z(), 17) + " " + fmt_g(p.box.hi.z(), 17);
  return m;
}

// ---- the run ----

struct Snapshot {
  std::vector<double> x, y, z, vx, vy, vz, r;
  std::vector<long> id;
  Box box;
};

template <class Law>
class Runner {
 public:
  Runner(const DemOptions& opt, const Packing& start, const typename Law::Params& params, const Timestep& ts,
         const ProgressFn& progress)
      : opt_(opt),
        start_(start),
        ts_(ts),
        progress_(progress),
        r_min_(opt.r_max / opt.radius_ratio),
        skin_(opt.skin > 0 ? opt.skin : 0.3 * r_min_),
        engine_(start, params, skin_, opt.threads),
        red_(engine_.threads()) {
    trace_.reserve(static_cast<std::size_t>(std::max(0L, opt.trace_steps)));
    const int n = engine_.size();
    r_full_.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) r_full_[i] = start.radii[i];
    for (auto* v : {&snap_.x, &snap_.y, &snap_.z, &snap_.vx, &snap_.vy, &snap_.vz, &snap_.r})
      v->resize(static_cast<std::size_t>(n));
    snap_.id.resize(static_cast<std::size_t>(n));
    m_min_ = sphere_mass(r_min_, opt.density);
  }

  Engine<Law>& engine() { return engine_; }
  long steps() const { return steps_; }
  long compression_steps() const { return compression_steps_; }
  bool converged() const { return converged_; }
  const std::vector<double>& trace() const { return trace_; }
  double last_ratio() const { return last_ratio_; }

  void compress() {
    take_snapshot();
    const double dt = ts_.dt;
    const int n = engine_.size();
    auto& r = engine_.radius();
    const auto& ids = engine_.ids();
    if (opt_.protocol == "growth") {
      const long G = opt_.growth_steps > 0 ? opt_.growth_steps : (opt_.relax == "md" ? 20000 : 2500);
      const double s0 = std::cbrt(opt_.lattice_fraction / opt_.volume_fraction);
      auto set_scale = [&](double s) {
        for (int q = 0; q < n; ++q) r[q] = s * r_full_[ids[q]];
      };
      set_scale(s0);
      engine_.rebuild();
      engine_.template compute_forces<true>();
      for (long g = 1; g <= G; ++g) {
        const double s = s0 + (1.0 - s0) * static_cast<double>(g) / static_cast<double>(G);
        md_step(dt, [&] { set_scale(s); });
        after_step("growth", g, G, false);
        if (steps_ >= opt_.max_steps) fail("growth did not finish within --max-steps " + std::to_string(opt_.max_steps));
      }
      set_scale(1.0);
    } else {
      // Walls move inward: to L(ν) at constant speed, or servo-controlled towards `pressure`.
      const double speed = opt_.wall_speed > 0 ? opt_.wall_speed : 0.05 * opt_.r_max / ts_.contact_time;
      const Eigen::Vector3d target_len = target_box_lengths();
      engine_.template compute_forces<true>();
      const Eigen::Vector3d centre = 0.5 * (engine_.box().lo + engine_.box().hi);
      long g = 0;
      long settled = 0;
      for (;;) {
        ++g;
        bool moving = false;
        auto& wv = engine_.wall_velocity();
        const Box& b = engine_.box();
        const Eigen::Vector3d L = b.lengths();
        for (int w = 0; w < 6; ++w) {
          const int ax = w / 2;
          const double inward = (w & 1) ? -1.0 : 1.0;
          double v = 0;
          if (opt_.pressure > 0) {
            const double area = L[(ax + 1) % 3] * L[(ax + 2) % 3];
            const double p = engine_.wall_force()[w] / area;
            v = speed * std::clamp(1.0 - p / opt_.pressure, -1.0, 1.0);
            moving = true;
          } else {
            const double remaining = 0.5 * (L[ax] - target_len[ax]);
            v = std::min(speed, remaining / dt);
            if (remaining > 1e-12 * target_len[ax]) moving = true;
          }
          wv[w] = inward * v;
        }
        if (!moving) break;
        md_step(dt, [&] {
          Box& bx = engine_.box();
          for (int w = 0; w < 6; ++w) {
            const int ax = w / 2;
            if (w & 1)
              bx.hi[ax] += wv[w] * dt;
            else
              bx.lo[ax] += wv[w] * dt;
          }
        });
        const long est = opt_.pressure > 0 ? 0 : g + static_cast<long>(0.5 * (L - target_len).maxCoeff() / (speed * dt));
        after_step("walls", g, est, false);
        if (opt_.pressure > 0 && g % 100 == 0) {
          bool ok = true;
          for (int w = 0; w < 6; ++w) {
            const int ax = w / 2;
            const double area = L[(ax + 1) % 3] * L[(ax + 2) % 3];
            ok = ok && std::abs(engine_.wall_force()[w] / area / opt_.pressure - 1.0) < 0.02;
          }
          settled = ok ? settled + 1 : 0;
          if (settled >= 5) break;
        }
        if (steps_ >= opt_.max_steps) fail("compression did not finish within " + std::to_string(opt_.max_steps) + " steps");
      }
      // Exact target box (strain mode), centred where it started.
      if (opt_.pressure <= 0) {
        engine_.box().lo = centre - 0.5 * target_len;
        engine_.box().hi = centre + 0.5 * target_len;
      }
      engine_.wall_velocity().fill(0.0);
    }
    compression_steps_ = steps_;
  }

  void relax_md() {
    const double dt = ts_.dt;
    engine_.template compute_forces<true>();
    double e_ref = -1;
    for (long k = 1;; ++k) {
      md_step(dt, [] {});
      if (k == 1) e_ref = engine_.kinetic_energy() + engine_.epot();
      if (after_step("relax-md", k, 0, true)) {
        const double e_now = last_ekin_ + engine_.epot();
        if (e_now > 1.05 * e_ref + 1e-300)
          fail("total energy grew from " + fmt_g(e_ref, 8) + " to " + fmt_g(e_now, 8) +
               " with fixed walls and damping (timestep too large?)");
        if (last_ratio_ <= opt_.epsilon) {
          converged_ = true;
          return;
        }
      }
      if (steps_ >= opt_.max_steps) fail_limit();
    }
  }

  // FIRE 2.0 (Guénolé et al. 2020, Algorithm 2 with semi-implicit Euler and the half-step
  // correction on a restart). Masses: uniform (m_min), which only rescales time for a minimiser
  // and equalises the contact frequencies of small and large spheres.
  void relax_fire() {
    constexpr int n_delay = 20, n_neg_max = 2000;
    constexpr double f_inc = 1.1, f_dec = 0.5, alpha0 = 0.25, f_alpha = 0.99;
    // dt_max: Guénolé et al. suggest ~10 MD steps, but our MD step is t_c/50 = 0.044 √(m/k)
    // while the contact network's highest mode (ω² up to ~4 z k/m, z ≈ 7) is unstable beyond
    // ~0.38 √(m/k) = 8.6 dt0; 6 dt0 keeps FIRE's largest step at 70 % of that limit.
    const double dt0 = ts_.dt, dt_max = 6.0 * dt0, dt_min = 0.02 * dt0;
    const double inv_m = 1.0 / m_min_;
    double dt = dt0, alpha = alpha0;
    long n_pos = 0, n_neg = 0;
    const int n = engine_.size();
    auto& x = engine_.x();
    auto& y = engine_.y();
    auto& z = engine_.z();
    auto& vx = engine_.vx();
    auto& vy = engine_.vy();
    auto& vz = engine_.vz();
    const auto& fx = engine_.fx();
    const auto& fy = engine_.fy();
    const auto& fz = engine_.fz();
    for (int i = 0; i < n; ++i) vx[i] = vy[i] = vz[i] = 0;
    engine_.template compute_forces<false>();
    const double e_start = engine_.epot();
    for (long k = 1;; ++k) {
      // One pass: P = F·v, |v|², F·v, |F|² (the norms of v + dt F/m follow for any dt).
      const auto s = red_.template sum<3>(n, [&](int i, double* acc) {
        acc[0] += fx[i] * vx[i] + fy[i] * vy[i] + fz[i] * vz[i];
        acc[1] += vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
        acc[2] += fx[i] * fx[i] + fy[i] * fy[i] + fz[i] * fz[i];
      });
      const double P = s[0];
      double v2 = s[1], fv = s[0];
      const double f2 = s[2];
      bool restart = false;
      if (P > 0) {
        ++n_pos;
        n_neg = 0;
        if (n_pos > n_delay) {
          dt = std::min(dt * f_inc, dt_max);
          alpha *= f_alpha;
        }
      } else {
        n_pos = 0;
        ++n_neg;
        if (n_neg > n_neg_max) fail("FIRE made no downhill progress for " + std::to_string(n_neg_max) + " steps");
        if (k > n_delay) {
          dt = std::max(dt * f_dec, dt_min);
          alpha = alpha0;
        }
        restart = true;
      }
      // |v'|² with v' = (restart ? 0 : v) + dt F/m.
      const double c = dt * inv_m;
      if (restart) v2 = fv = 0;
      const double vnew2 = v2 + 2 * c * fv + c * c * f2;
      const double mix = f2 > 0 ? alpha * std::sqrt(vnew2 / f2) : 0.0;
      const double keep = 1.0 - alpha;
      const double back = restart ? 0.5 * dt : 0.0;
#pragma omp parallel for num_threads(engine_.threads()) schedule(static)
      for (int i = 0; i < n; ++i) {
        double ux = vx[i], uy = vy[i], uz = vz[i];
        if (restart) {
          x[i] -= back * ux;
          y[i] -= back * uy;
          z[i] -= back * uz;
          ux = uy = uz = 0;
        }
        ux += c * fx[i];
        uy += c * fy[i];
        uz += c * fz[i];
        ux = keep * ux + mix * fx[i];
        uy = keep * uy + mix * fy[i];
        uz = keep * uz + mix * fz[i];
        vx[i] = ux;
        vy[i] = uy;
        vz[i] = uz;
        x[i] += dt * ux;
        y[i] += dt * uy;
        z[i] += dt * uz;
      }
      engine_.maybe_rebuild();
      engine_.template compute_forces<false>();
      ++steps_;
      if (check_and_report("relax-fire", k, 0, true, 50)) {
        if (!(engine_.epot() < 100.0 * e_start + 1e-300))
          fail("FIRE: potential energy grew from " + fmt_g(e_start, 8) + " to " + fmt_g(engine_.epot(), 8));
        // The full analysis (rattlers, residual) only once the cheap bound over all particles
        // is close: it is serial and costs about as much as ten steps.
        auto near = [&] {
          const double mean_f = engine_.mean_contact_force();
          return opt_.residual <= 0 || (mean_f > 0 && engine_.max_net_force() <= 4.0 * opt_.residual * mean_f);
        };
        if (last_ratio_ <= opt_.epsilon && near()) {
          const auto a = analyse(engine_);
          last_residual_ = a.stats.force_balance_residual;
          if (opt_.residual <= 0 || last_residual_ <= opt_.residual) {
            converged_ = true;
            return;
          }
        }
      }
      if (steps_ >= opt_.max_steps) fail_limit();
    }
  }

  [[noreturn]] void fail(const std::string& why) {
    if (!opt_.failure_dump.empty() && have_snapshot_) {
      Packing p = start_;
      for (std::size_t s = 0; s < snap_.id.size(); ++s) {
        const long i = snap_.id[s];
        p.positions.col(i) << snap_.x[s], snap_.y[s], snap_.z[s];
        p.velocities.col(i) << snap_.vx[s], snap_.vy[s], snap_.vz[s];
        p.radii[i] = snap_.r[s];
      }
      p.box = snap_.box;
      write_lammps_dump(opt_.failure_dump, p, snap_step_);
      throw NumericalError(why + " at step " + std::to_string(steps_) + "; last good state (step " +
                           std::to_string(snap_step_) + ") written to " + opt_.failure_dump);
    }
    throw NumericalError(why + " at step " + std::to_string(steps_));
  }

 private:
  Eigen::Vector3d target_box_lengths() const {
    double v = 0;
    for (double r : r_full_) v += r * r * r;
    const double L = std::cbrt(4.0 / 3.0 * M_PI * v / opt_.volume_fraction);
    return Eigen::Vector3d(L, L, L);
  }

  template <class Between>
  void md_step(double dt, Between&& between) {
    velocity_verlet_step(engine_, dt, between);
    ++steps_;
    if (steps_ <= opt_.trace_steps) trace_.push_back(engine_.kinetic_energy());
  }

  bool after_step(const char* phase, long k, long total, bool relaxing) {
    return check_and_report(phase, k, total, relaxing, 100);
  }

  // Every `every` steps: divergence checks, snapshot of the good state, Ekin/Epot; progress line
  // every ~2 s. Returns true on a check step.
  bool check_and_report(const char* phase, long k, long total, bool relaxing, long every) {
    if (k % every != 0) return false;
    last_ekin_ = engine_.kinetic_energy();
    const double ep = engine_.epot();
    if (!std::isfinite(last_ekin_) || !std::isfinite(ep)) fail("NaN or infinite energy");
    if (engine_.max_overlap() > r_min_)
      fail("overlap " + fmt_g(engine_.max_overlap()) + " beyond r_min = " + fmt_g(r_min_) +
           " (timestep too large or compression too fast)");
    last_ratio_ = ep > 0 ? last_ekin_ / ep : INFINITY;
    take_snapshot();
    const double now = seconds_since(t0_);
    if (progress_ && now - last_print_ >= 2.0) {
      const double rate = static_cast<double>(steps_ - last_steps_) * engine_.size() / (now - last_print_);
      std::ostringstream line;
      line << "dem: " << phase << " step " << k;
      if (total > 0) line << "/" << total;
      line << "  Ekin/Epot " << fmt_g(last_ratio_, 3) << "  " << fmt_g(rate, 3) << " particle-steps/s  rebuilds "
           << engine_.rebuilds();
      if (total > 0 && rate > 0)
        line << "  ETA " << fmt_g(static_cast<double>(total - k) * engine_.size() / rate, 3) << " s";
      if (relaxing && std::isfinite(prev_ratio_) && prev_ratio_ > 0 && last_ratio_ > 0 && last_ratio_ < prev_ratio_) {
        const double slope = (std::log(prev_ratio_) - std::log(last_ratio_)) / (now - last_print_);
        if (last_ratio_ > opt_.epsilon && slope > 0)
          line << "  ETA ~" << fmt_g((std::log(last_ratio_) - std::log(opt_.epsilon)) / slope, 3) << " s";
      }
      progress_(line.str());
      prev_ratio_ = last_ratio_;
      last_print_ = now;
      last_steps_ = steps_;
    }
    return true;
  }

  void take_snapshot() {
    const int n = engine_.size();
    for (int s = 0; s < n; ++s) {
      snap_.x[s] = engine_.x()[s];
      snap_.y[s] = engine_.y()[s];
      snap_.z[s] = engine_.z()[s];
      snap_.vx[s] = engine_.vx()[s];
      snap_.vy[s] = engine_.vy()[s];
      snap_.vz[s] = engine_.vz()[s];
      snap_.r[s] = engine_.radius()[s];
      snap_.id[s] = engine_.ids()[s];
    }
    snap_.box = engine_.box();
    snap_step_ = steps_;
    have_snapshot_ = true;
  }

  [[noreturn]] void fail_limit() {
    fail("Ekin/Epot = " + fmt_g(last_ratio_) + " (residual " + fmt_g(last_residual_) + ") still above the target after --max-steps " +
         std::to_string(opt_.max_steps));
  }

  const DemOptions& opt_;
  const Packing& start_;
  Timestep ts_;
  ProgressFn progress_;
  double r_min_, skin_;
  Engine<Law> engine_;
  Reducer red_;
  std::vector<double> r_full_;
  double m_min_ = 1;
  long steps_ = 0, compression_steps_ = 0;
  bool converged_ = false;
  double last_ekin_ = 0, last_ratio_ = INFINITY, prev_ratio_ = INFINITY, last_residual_ = INFINITY;
  Clock::time_point t0_ = Clock::now();
  double last_print_ = 0;
  long last_steps_ = 0;
  Snapshot snap_;
  std::vector<double> trace_;
  long snap_step_ = 0;
  bool have_snapshot_ = false;
};

}  // namespace

// ---- public API ----

void validate_options(const DemOptions& o) {
  auto bad = [](const std::string& m) { throw InputError(m); };
  if (o.particles < 2) bad("--particles: need N >= 2, got " + std::to_string(o.particles));
  if (o.particles > 50'000'000) bad("--particles: N = " + std::to_string(o.particles) + " is beyond this code's range (use LAMMPS and `granforce import lammps`)");
  if (!(o.radius_ratio >= 1.0) || !std::isfinite(o.radius_ratio))
    bad("--radius-ratio: r_max/r_min must be >= 1, got " + fmt_g(o.radius_ratio));
  if (!(o.volume_fraction > 0.0 && o.volume_fraction < 0.9))
    bad("--volume-fraction: ν must lie in (0, 0.9), got " + fmt_g(o.volume_fraction));
  if (!(o.r_max > 0) || !std::isfinite(o.r_max)) bad("--r-max: must be > 0");
  if (!(o.density > 0)) bad("--density: must be > 0");
  if (o.protocol != "growth" && o.protocol != "pressure")
    bad("--protocol: '" + o.protocol + "' is neither growth nor pressure");
  if (o.relax != "md" && o.relax != "fire") bad("--relax: '" + o.relax + "' is neither md nor fire");
  if (o.law.law != "lsd" && o.law.law != "hertz" && o.law.law != "hysteretic")
    bad("--law: unknown contact law '" + o.law.law + "' (lsd, hertz, hysteretic)");
  if (!(o.law.k > 0)) bad("--kn: stiffness must be > 0");
  if (o.law.law == "hysteretic" && !(o.law.k2 >= o.law.k))
    bad("--k2: the unloading stiffness must be >= the loading stiffness --kn");
  if (o.law.gamma < 0 && !(o.law.restitution > 0 && o.law.restitution <= 1))
    bad("--restitution: must lie in (0, 1], got " + fmt_g(o.law.restitution));
  if (o.threads < 1) bad("--threads: must be >= 1");
  if (!(o.epsilon > 0)) bad("--epsilon: must be > 0");
  if (o.dt < 0 || !(o.dt_fraction > 0)) bad("--dt: must be > 0");
  if (!(o.lattice_fraction > 0 && o.lattice_fraction <= 0.3)) bad("--lattice-fraction: must lie in (0, 0.3]");
  if (o.lattice_fraction >= o.volume_fraction) bad("--volume-fraction: must exceed the initial lattice fraction " + fmt_g(o.lattice_fraction));
  if (o.pressure < 0) bad("--pressure: must be >= 0");
  if (o.max_steps < 1) bad("--max-steps: must be >= 1");
  if (o.protocol == "growth" && o.growth_steps > o.max_steps)
    bad("--growth-steps " + std::to_string(o.growth_steps) + ": more than --max-steps " + std::to_string(o.max_steps));
  const double r_min = o.r_max / o.radius_ratio;
  const LawSpec law = resolve_law(o.law, r_min, o.density);
  const Timestep ts = timestep_for(law, r_min, o.density, o.dt, o.dt_fraction);
  if (ts.dt > ts.stability_limit && !o.allow_unstable)
    bad("--dt: " + fmt_g(ts.dt) + " exceeds the velocity-Verlet stability limit 2/ω0 = 2√(m*/k) = " +
        fmt_g(ts.stability_limit) + " of the smallest pair (t_c = " + fmt_g(ts.contact_time) +
        "); use --allow-unstable to cross it");
}

LawSpec resolve_law(const LawSpec& law, double r_min, double density) {
  LawSpec s = law;
  const double m_eff = 0.5 * sphere_mass(r_min, density);
  if (s.law == "hertz" && s.delta_ref <= 0) s.delta_ref = 0.01 * r_min;
  if (s.gamma < 0) {
    if (s.law == "lsd") {
      s.gamma = lsd_gamma_from_restitution(s.k, m_eff, s.restitution);
    } else if (s.law == "hertz") {
      // Linearised at δ_ref: k_lin = (3/2) k √δ_ref, dashpot √δ γ ≈ γ_lin at δ_ref.
      const double k_lin = 1.5 * s.k * std::sqrt(s.delta_ref);
      s.gamma = lsd_gamma_from_restitution(k_lin, m_eff, s.restitution) / std::sqrt(s.delta_ref);
    } else {
      s.gamma = lsd_gamma_from_restitution(s.k2, m_eff, s.restitution);
    }
  }
  return s;
}

Timestep timestep_for(const LawSpec& s, double r_min, double density, double dt_requested, double dt_fraction) {
  const double m_eff = 0.5 * sphere_mass(r_min, density);
  double k = s.k, gamma_lin = s.gamma;
  if (s.law == "hertz") {
    k = 1.5 * s.k * std::sqrt(s.delta_ref);
    gamma_lin = s.gamma * std::sqrt(s.delta_ref);
  } else if (s.law == "hysteretic") {
    k = s.k2;
  }
  Timestep t;
  t.contact_time = lsd_contact_time(k, gamma_lin, m_eff);
  if (!std::isfinite(t.contact_time)) t.contact_time = M_PI * std::sqrt(m_eff / k);  // overdamped
  t.stability_limit = 2.0 * std::sqrt(m_eff / k);
  t.dt = dt_requested > 0 ? dt_requested : t.contact_time / dt_fraction;
  return t;
}

Packing initial_packing(const DemOptions& opt) {
  validate_options(opt);
  const long N = opt.particles;
  const double r_min = opt.r_max / opt.radius_ratio;
  Packing p;
  p.law = resolve_law(opt.law, r_min, opt.density);
  p.density = opt.density;
  p.seed = opt.seed;
  p.radii.resize(N);
  Rng radii_rng = make_stream(opt.seed, 0);
  boost::random::uniform_real_distribution<double> ur(r_min, opt.r_max);
  double v = 0;
  for (long i = 0; i < N; ++i) {
    p.radii[i] = opt.radius_ratio == 1.0 ? opt.r_max : ur(radii_rng);
    v += p.radii[i] * p.radii[i] * p.radii[i];
  }
  const double L = std::cbrt(4.0 / 3.0 * M_PI * v / opt.volume_fraction);
  const long side = static_cast<long>(std::ceil(std::cbrt(static_cast<double>(N)) - 1e-9));
  double Lbox = L;
  if (opt.protocol == "pressure") {
    Lbox = L * std::cbrt(opt.volume_fraction / opt.lattice_fraction);
    Lbox = std::max(Lbox, static_cast<double>(side) * 2.0 * opt.r_max * 1.05);
  }
  const double a = Lbox / static_cast<double>(side);
  p.box.lo = Eigen::Vector3d::Zero();
  p.box.hi = Eigen::Vector3d(Lbox, Lbox, Lbox);
  p.positions.resize(3, N);
  p.velocities.resize(3, N);
  const Timestep ts = timestep_for(p.law, r_min, opt.density, opt.dt, opt.dt_fraction);
  const double v0 = opt.initial_speed * opt.r_max / ts.contact_time;
  Rng vel_rng = make_stream(opt.seed, 1);
  boost::random::uniform_real_distribution<double> uv(-v0, v0);
  for (long i = 0; i < N; ++i) {
    const long ix = i % side, iy = (i / side) % side, iz = i / (side * side);
    p.positions.col(i) << (static_cast<double>(ix) + 0.5) * a, (static_cast<double>(iy) + 0.5) * a,
        (static_cast<double>(iz) + 0.5) * a;
    const double a0 = uv(vel_rng), a1 = uv(vel_rng), a2 = uv(vel_rng);
    p.velocities.col(i) << a0, a1, a2;
  }
  return p;
}

DemResult make_packing(const DemOptions& opt, const ProgressFn& progress) {
  validate_options(opt);
  const auto t0 = Clock::now();
  const Packing start = initial_packing(opt);
  const double r_min = opt.r_max / opt.radius_ratio;
  const Timestep ts = timestep_for(start.law, r_min, opt.density, opt.dt, opt.dt_fraction);
  return with_law(start.law, [&](auto law, const auto& params) {
    using Law = decltype(law);
    Runner<Law> run(opt, start, params, ts, progress);
    const auto t_c0 = Clock::now();
    run.compress();
    const double t_comp = seconds_since(t_c0);
    const auto t_r0 = Clock::now();
    if (opt.relax == "md")
      run.relax_md();
    else
      run.relax_fire();
    const double t_relax = seconds_since(t_r0);
    DemResult res;
    Engine<Law>& e = run.engine();
    auto a = analyse(e);
    res.packing = to_packing(e, start);
    res.stats = a.stats;
    res.contacts = std::move(a.contacts);
    DemStats& s = res.stats;
    s.ekin_over_epot = run.last_ratio();
    s.steps = run.steps();
    s.compression_steps = run.compression_steps();
    s.relaxation_steps = run.steps() - run.compression_steps();
    s.wall_seconds = seconds_since(t0);
    s.particle_steps_per_second = static_cast<double>(s.steps) * static_cast<double>(opt.particles) / s.wall_seconds;
    s.dt = ts.dt;
    s.contact_time = ts.contact_time;
    s.stability_limit = ts.stability_limit;
    s.relax = opt.relax;
    s.protocol = opt.protocol;
    s.converged = run.converged();
    s.compression_seconds = t_comp;
    s.relaxation_seconds = t_relax;
    res.ekin_trace = run.trace();
    auto params_map = packing_parameters(res.packing, s.volume_fraction);
    params_map["protocol"] = opt.protocol;
    params_map["relax"] = opt.relax;
    params_map["radius_ratio"] = fmt_g(opt.radius_ratio, 17);
    params_map["threads"] = std::to_string(opt.threads);
    params_map["epsilon"] = fmt_g(opt.epsilon, 17);
    params_map["dt"] = fmt_g(ts.dt, 17);
    res.walls = fields_from(a, e, "dem", opt.seed, params_map, opt.r_max);
    return res;
  });
}

DemStats analyse_packing(const Packing& p, int threads) {
  return with_law(p.law, [&](auto law, const auto& params) {
    using Law = decltype(law);
    Engine<Law> e(p, params, 0.3 * p.radii.minCoeff(), threads);
    return analyse(e).stats;
  });
}

std::array<WallForceField, 6> wall_fields(const Packing& p, const std::string& source,
                                          const std::map<std::string, std::string>& parameters) {
  return with_law(p.law, [&](auto law, const auto& params) {
    using Law = decltype(law);
    Engine<Law> e(p, params, 0.3 * p.radii.minCoeff(), 1);
    const auto a = analyse(e);
    auto m = packing_parameters(p, p.volume_fraction());
    for (const auto& [k, v] : parameters) m[k] = v;
    return fields_from(a, e, source, p.seed, m, p.radii.maxCoeff());
  });
}

std::vector<BulkContact> bulk_contacts(const Packing& p) {
  return with_law(p.law, [&](auto law, const auto& params) {
    using Law = decltype(law);
    Engine<Law> e(p, params, 0.3 * p.radii.minCoeff(), 1);
    return analyse(e).contacts;
  });
}

}  // namespace granforce::dem
