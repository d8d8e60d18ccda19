// Relaxation by L-BFGS on the elastic energy (`--relax lbfgs`): limited-memory BFGS (Nocedal,
// Math. Comp. 35, 773 (1980); Liu & Nocedal, Math. Prog. 45, 503 (1989), two-loop recursion)
// with a backtracking (Armijo) line search, until Ekin/Epot <= ε and the force-balance residual
// <= `residual`, the same criterion as FIRE's (dem/fire.h). A step is one force evaluation.
//
// Why L-BFGS beside FIRE: it has no velocity and so no restart that zeroes the motion of the whole
// box when one region overshoots; the step length comes from the curvature of the last m moves.
// After the same 2500-step MD growth it reached static in 5831 and 9810 steps at N = 8000 and
// 20 000 (seed 1), against FIRE's 10 050 and 21 350 (dem/NOTES.md, session 5).
//
// Why its growth is five times shorter (500 steps, with the hold of dem/options.h): a quicker
// squeeze leaves L-BFGS fewer steps, and the fewer the larger the box. Steps to static, seeds
// 1, 2, 3 (dem/NOTES.md, session 9): N = 8000: 4528, 5286, 7931; 20 000: 12 412, 6387, 8736;
// 10⁵: 13 543, 11 987, 24 248. FIRE after its 2500-step growth: 10 200; 15 700, 27 600, 17 900;
// 47 300 (seed 1).
//
// Ekin for the criterion: a minimiser has no velocity, so each iteration's move is stored as the
// velocity it would be over one MD step, v = Δx/dt0. Ekin/Epot <= ε then bounds the last move;
// since one iteration moves much further than one MD step, this is stricter than FIRE's Ekin.
//
// Every vector is kept by particle id (3 id + axis), not by slot: the neighbour list's rebuilds
// re-sort the slots, the ids stay. Every dot product is a fixed-order sum over ids
// (dem/thread_sums.h), so 1 and 2 threads give the same bytes.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "dem/minimiser_static_check.h"
#include "dem/run_control.h"

namespace granforce::dem {

template <class Law>
void relax_lbfgs(Run<Law>& run) {
  Engine<Law>& engine = run.engine();
  const DemOptions& opt = run.opt();
  // m = 8 pairs (m = 4 and 16 took 7292 and 8135 steps at N = 8000, seed 1; 8: 5831); no particle
  // moves more than 0.1 r_min per iteration (0.03 and 0.3: 8538 and 8145 steps).
  constexpr int m = 8;
  constexpr double c1 = 1e-4;       // Armijo's sufficient decrease
  constexpr int max_halvings = 30;  // a = 2^-30: the direction is useless, forget the pairs
  const double max_move = 0.1 * run.r_min();
  const double dt0 = run.timestep().dt;
  const int n = engine.size();
  const std::size_t n3 = 3 * static_cast<std::size_t>(n);
  const int threads = engine.threads();
  auto& x = engine.x();
  auto& y = engine.y();
  auto& z = engine.z();
  auto& vx = engine.vx();
  auto& vy = engine.vy();
  auto& vz = engine.vz();
  const auto& fx = engine.fx();
  const auto& fy = engine.fy();
  const auto& fz = engine.fz();
  const auto& ids = engine.ids();
  std::vector<double> x0(n3), g(n3), g_old(n3), d(n3), q(n3), alpha(m), rho(m);
  std::vector<std::vector<double>> S(m, std::vector<double>(n3)), Y(m, std::vector<double>(n3));
  int stored = 0, head = 0;  // ring of the last `stored` pairs (s, y); head: the next to write
  double gamma = 0;          // H0 = gamma I from the newest pair (Nocedal & Wright eq. 7.20); 0: none yet

  auto dot = [&](const std::vector<double>& a, const std::vector<double>& b) {
    return engine.sums().template sum<1>(n, [&](int i, double* acc) {
      const std::size_t o = 3 * static_cast<std::size_t>(i);
      acc[0] += a[o] * b[o] + a[o + 1] * b[o + 1] + a[o + 2] * b[o + 2];
    })[0];
  };
  auto axpy = [&](std::vector<double>& out, double a, const std::vector<double>& v) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t o = 0; o < n3; ++o) out[o] += a * v[o];
  };
  // q = (q + c v) · scale, then the fixed-order sum w·q, in one pass.
  auto axpy_dot = [&](double c, const std::vector<double>& v, double scale, const std::vector<double>& w) {
    return engine.sums().template sum<1>(n, [&](int i, double* acc) {
      const std::size_t o = 3 * static_cast<std::size_t>(i);
      for (std::size_t a = o; a < o + 3; ++a) {
        q[a] += c * v[a];
        q[a] *= scale;
      }
      acc[0] += w[o] * q[o] + w[o + 1] * q[o + 1] + w[o + 2] * q[o + 2];
    })[0];
  };
  // g = -F and x0 = the positions, by id.
  auto gather = [&] {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int s = 0; s < n; ++s) {
      const std::size_t o = 3 * static_cast<std::size_t>(ids[s]);
      g[o] = -fx[s], g[o + 1] = -fy[s], g[o + 2] = -fz[s];
      x0[o] = x[s], x0[o + 1] = y[s], x0[o + 2] = z[s];
    }
  };
  // Positions x0 + a d and velocities a d / dt0, then forces: one step.
  auto place = [&](double a) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int s = 0; s < n; ++s) {
      const std::size_t o = 3 * static_cast<std::size_t>(ids[s]);
      x[s] = x0[o] + a * d[o];
      y[s] = x0[o + 1] + a * d[o + 1];
      z[s] = x0[o + 2] + a * d[o + 2];
      vx[s] = a * d[o] / dt0;
      vy[s] = a * d[o + 1] / dt0;
      vz[s] = a * d[o + 2] / dt0;
    }
    engine.maybe_rebuild();
    engine.template compute_forces<false>();
    run.count_step();
  };
  // Steepest descent scaled so that the rms move is 1e-3 max_move (the first step, and after a reset).
  auto steepest = [&] {
    const double g2 = dot(g, g);
    if (!(g2 > 0))
      run.fail("L-BFGS: every force is zero (Epot = " + display(engine.epot(), 4) +
               "): nothing to relax, the packing is not jammed at this volume fraction");
    const double h = g2 > 0 ? 1e-3 * max_move / std::sqrt(g2 / n) : 0.0;
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t o = 0; o < n3; ++o) q[o] = h * g[o];
  };

  for (int i = 0; i < n; ++i) vx[i] = vy[i] = vz[i] = 0;
  engine.template compute_forces<false>();
  const double e_start = engine.epot();
  double e = e_start;
  gather();
  int failed_searches = 0;
  for (long k = 1;; ++k) {
    // q = H g by the two-loop recursion; the direction is d = -q.
    // Each axpy is fused with the dot product that follows it (one pass over the vectors where
    // there were two; the same operations on each element, so the same bytes): newest pair to
    // oldest, alpha_j = rho_j s_j·q and q -= alpha_j y_j; then q *= gamma; then oldest to newest,
    // q += (alpha_j - rho_j y_j·q) s_j.
    if (stored == 0) {
      steepest();
    } else {
      const int newest = (head - 1 + m) % m, oldest = (head - stored + m) % m;
      double sq = engine.sums().template sum<1>(n, [&](int i, double* acc) {
        const std::size_t o = 3 * static_cast<std::size_t>(i);
        q[o] = g[o], q[o + 1] = g[o + 1], q[o + 2] = g[o + 2];
        acc[0] += S[newest][o] * q[o] + S[newest][o + 1] * q[o + 1] + S[newest][o + 2] * q[o + 2];
      })[0];
      for (int t = 0; t + 1 < stored; ++t) {
        const int j = (head - 1 - t + m) % m;
        alpha[j] = rho[j] * sq;
        sq = axpy_dot(-alpha[j], Y[j], 1.0, S[(head - 2 - t + m) % m]);
      }
      alpha[oldest] = rho[oldest] * sq;
      double yq = axpy_dot(-alpha[oldest], Y[oldest], gamma, Y[oldest]);
      for (int t = stored - 1; t > 0; --t) {
        const int j = (head - 1 - t + m) % m;
        yq = axpy_dot(alpha[j] - rho[j] * yq, S[j], 1.0, Y[(head - t + m) % m]);
      }
      axpy(q, alpha[newest] - rho[newest] * yq, S[newest]);
    }
    double gd = -dot(g, q);
    if (!(gd < 0)) {  // not downhill (the pairs no longer describe the landscape): forget them
      stored = 0;
      steepest();
      gd = -dot(g, q);
    }
    // d = -q, shortened so that no particle moves more than max_move.
    double q2max = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : q2max)
    for (int i = 0; i < n; ++i) {
      const std::size_t o = 3 * static_cast<std::size_t>(i);
      q2max = std::max(q2max, q[o] * q[o] + q[o + 1] * q[o + 1] + q[o + 2] * q[o + 2]);
    }
    const double shorten = q2max > max_move * max_move ? max_move / std::sqrt(q2max) : 1.0;
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t o = 0; o < n3; ++o) d[o] = -shorten * q[o];
    gd *= shorten;
    // Backtracking line search. A rise within the energy's rounding (a sum of N terms; 1e-12 of
    // Epot is 100 times the rounding of N = 10^6 terms) is accepted: near the minimum, Armijo's
    // decrease is below what the energy can resolve. A step that drives the largest overlap past
    // r_min (or, from a state already past it, further) is shortened too, although the energy
    // falls, since the run's check would stop there with a failure. A guard, not a measured cure:
    // the failures at step 600 first taken for L-BFGS's (N = 8000 seed 2, 10⁵ seed 1) were the
    // growth's, at held radii (dem/options.h).
    const double e_tol = 1e-12 * std::abs(e);
    const double overlap_cap = std::max(run.r_min(), engine.max_overlap());
    double a = 1.0;
    int halvings = 0;
    for (;;) {
      place(a);
      if (engine.max_overlap() <= overlap_cap && engine.epot() <= e + c1 * a * gd + e_tol) break;
      if (++halvings > max_halvings) break;
      a *= 0.5;
      if (run.steps() >= opt.max_steps) run.fail_limit();
    }
    if (halvings > max_halvings) {
      place(0.0);  // back to x0
      if (stored == 0 && ++failed_searches >= 2)
        run.fail("L-BFGS: no lower energy along the steepest descent (line search failed twice)");
      stored = 0;
    } else {
      failed_searches = 0;
    }
    // The new pair: s = a d, y = g_new - g_old (kept only where the curvature s·y is positive).
    g_old.swap(g);
    gather();
    e = engine.epot();
    if (halvings <= max_halvings) {
      std::vector<double>& s_new = S[head];
      std::vector<double>& y_new = Y[head];
#pragma omp parallel for num_threads(threads) schedule(static)
      for (std::size_t o = 0; o < n3; ++o) {
        s_new[o] = a * d[o];
        y_new[o] = g[o] - g_old[o];
      }
      const double sy = dot(s_new, y_new), yy = dot(y_new, y_new);
      if (sy > 0 && yy > 0) {
        rho[head] = 1.0 / sy;
        gamma = sy / yy;
        head = (head + 1) % m;
        stored = std::min(stored + 1, m);
      }
    }
    if (minimiser_reached_static(run, "relax-lbfgs", "L-BFGS", k, e_start)) return;
    if (run.steps() >= opt.max_steps) run.fail_limit();
  }
}

}  // namespace granforce::dem
