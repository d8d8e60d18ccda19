// Relaxation by L-BFGS on the elastic energy (`--relax lbfgs`): limited-memory BFGS (Nocedal,
// Math. Comp. 35, 773 (1980); Liu & Nocedal, Math. Prog. 45, 503 (1989); H g in the compact form,
// dem/lbfgs_history.h) with a backtracking (Armijo) line search, until Ekin/Epot <= ε and the
// force-balance residual <= `residual`, the same criterion as FIRE's (dem/fire.h). A step is one
// force evaluation.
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
// Every vector is kept by particle, in the slot order of the start (3 k + axis for the particle
// that was in slot k): the neighbour list's rebuilds re-sort the slots, and a particle's index
// must stay. Why not by id, as before session 15: ids are in no spatial order, so every gather
// and placement read and wrote memory at random (a tenth of the run at N = 10⁵); the slots move
// little during a relaxation, so the start's order stays nearly the slots' order. Every dot
// product is a fixed-order sum over that index (dem/thread_sums.h), so 1 and 2 threads give the
// same bytes.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "dem/lbfgs_history.h"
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
  BigVector<double> x0(n3), g(n3), g_old(n3), q(n3);
  // index[s]: the vectors' index of the particle now in slot s, renewed after each rebuild.
  std::vector<int> start_index(n), index(n);
  for (int s = 0; s < n; ++s) start_index[ids[s]] = s;
  long indexed_at = -1;  // the rebuild count that index[] belongs to
  auto renew_index = [&] {
    if (engine.rebuilds() == indexed_at) return;
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int s = 0; s < n; ++s) index[s] = start_index[ids[s]];
    indexed_at = engine.rebuilds();
  };
  LbfgsHistory<m> history(n, engine.sums());  // the pairs (s, y) and H g (dem/lbfgs_history.h)

  auto dot = [&](const BigVector<double>& a, const BigVector<double>& b) {
    return engine.sums().template sum<1>(n, [&](int i, double* acc) {
      const std::size_t o = 3 * static_cast<std::size_t>(i);
      acc[0] += a[o] * b[o] + a[o + 1] * b[o + 1] + a[o + 2] * b[o + 2];
    })[0];
  };
  // g = -F and x0 = the positions.
  auto gather = [&] {
    renew_index();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int s = 0; s < n; ++s) {
      const std::size_t o = 3 * static_cast<std::size_t>(index[s]);
      g[o] = -fx[s], g[o + 1] = -fy[s], g[o + 2] = -fz[s];
      x0[o] = x[s], x0[o + 1] = y[s], x0[o + 2] = z[s];
    }
  };
  // Positions x0 + c q and velocities c q / dt0, then forces: one step (c = a times the
  // direction's scale, d = c q).
  auto place = [&](double c) {
    renew_index();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int s = 0; s < n; ++s) {
      const std::size_t o = 3 * static_cast<std::size_t>(index[s]);
      x[s] = x0[o] + c * q[o];
      y[s] = x0[o + 1] + c * q[o + 1];
      z[s] = x0[o + 2] + c * q[o + 2];
      vx[s] = c * q[o] / dt0;
      vy[s] = c * q[o + 1] / dt0;
      vz[s] = c * q[o + 2] / dt0;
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
  bool moved = false;  // the last iteration moved by c_step q: renew() forms its pair
  double c_step = 0;
  for (long k = 1;; ++k) {
    // q = H g: the pass that takes the last move's pair and the dot products with g, then the
    // compact form's pass (dem/lbfgs_history.h), which also gives the largest |q_i|²; steepest
    // descent while no pair is kept, with a pass of its own for that largest |q_i|².
    history.renew(g, moved ? &q : nullptr, c_step, &g_old);
    double q2max = 0;
    double gd = history.stored() > 0 ? -history.apply(g, q, &q2max) : 0.0;
    if (!(gd < 0)) {  // no pair, or not downhill (the pairs no longer describe the landscape): forget them
      history.clear();
      steepest();
      gd = -dot(g, q);
      q2max = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : q2max)
      for (int i = 0; i < n; ++i) q2max = std::max(q2max, particle_norm2(q.data(), 3 * static_cast<std::size_t>(i)));
    }
    // d = -shorten q, where shorten keeps every particle's move within max_move.
    const double shorten = q2max > max_move * max_move ? max_move / std::sqrt(q2max) : 1.0;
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
      place(-a * shorten);
      if (engine.max_overlap() <= overlap_cap && engine.epot() <= e + c1 * a * gd + e_tol) break;
      if (++halvings > max_halvings) break;
      a *= 0.5;
      if (run.steps() >= opt.max_steps) run.fail_limit();
    }
    moved = halvings <= max_halvings;
    if (!moved) {
      place(0.0);  // back to x0
      if (history.stored() == 0 && ++failed_searches >= 2)
        run.fail("L-BFGS: no lower energy along the steepest descent (line search failed twice)");
      history.clear();
    } else {
      failed_searches = 0;
      c_step = -a * shorten;  // s = c_step q, formed by the next renew()
    }
    g_old.swap(g);
    gather();
    e = engine.epot();
    if (minimiser_reached_static(run, "relax-lbfgs", "L-BFGS", k, e_start)) return;
    if (run.steps() >= opt.max_steps) run.fail_limit();
  }
}

}  // namespace granforce::dem
