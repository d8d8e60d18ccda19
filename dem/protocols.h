// The compression protocols (dem/make_packing.h describes them): growth of the radii in the
// final box, or walls moving inward (to L(ν) at constant speed, or servo-controlled towards a
// pressure). Both are damped MD (velocity Verlet) through the run's bookkeeping.
#pragma once

#include <algorithm>
#include <cmath>

#include "dem/run_control.h"

namespace granforce::dem {

// Radii grow linearly from the lattice size s0 = (lattice_fraction/ν)^(1/3) to full size over
// the plan's growth steps (dem/options.h: default_growth_steps). While the largest overlap of
// the last force evaluation exceeds the plan's growth_hold (× r_min; RunPlan says why and when),
// the radii hold and the step is damped MD at the same radii.
template <class Law>
void compress_growth(Run<Law>& run) {
  const DemOptions& opt = run.opt();
  Engine<Law>& engine = run.engine();
  const double dt = run.timestep().dt;
  const int n = engine.size();
  auto& r = engine.radius();
  const auto& ids = engine.ids();
  const long G = run.plan().growth_steps;
  const double s0 = std::cbrt(opt.lattice_fraction / opt.volume_fraction);
  auto set_scale = [&](double s) {
    for (int q = 0; q < n; ++q) r[q] = s * run.full_radius(ids[q]);
  };
  set_scale(s0);
  engine.rebuild();
  engine.template compute_forces<true>();
  // A hold that lasts two contact times of the largest pair (283 steps at ratio 2) finds overlaps
  // that are the packing's own, not an overshoot (ν = 0.80 at ratio 3 holds at 0.946 of full size);
  // the growth then goes on without holding, and the check against r_min stays.
  const double hold = run.plan().growth_hold;
  double hold_overlap = hold > 0 ? hold * run.r_min() : INFINITY;
  const long max_hold = std::lround(2.0 * run.timestep().contact_time / dt *
                                    std::pow(std::max(1.0, opt.radius_ratio), 1.5));
  long held = 0;  // consecutive holds
  for (long g = 0, k = 1; g < G; ++k) {
    held = engine.max_overlap() <= hold_overlap ? 0 : held + 1;
    if (held > max_hold) {
      hold_overlap = INFINITY;
      held = 0;
    }
    if (held == 0) ++g;
    const double s = s0 + (1.0 - s0) * static_cast<double>(g) / static_cast<double>(G);
    run.md_step(dt, [&] { set_scale(s); });
    run.after_step("growth", k, G, false);
    if (run.steps() >= run.opt().max_steps)
      run.fail("growth did not finish within --max-steps " + std::to_string(run.opt().max_steps));
  }
  set_scale(1.0);
}

// The cube of volume fraction ν for the full radii.
inline Eigen::Vector3d target_box_lengths(const std::vector<double>& r_full, double nu) {
  double v = 0;
  for (double r : r_full) v += r * r * r;
  const double L = std::cbrt(4.0 / 3.0 * M_PI * v / nu);
  return Eigen::Vector3d(L, L, L);
}

// Walls move inward: to L(ν) at constant speed, or servo-controlled towards `pressure`.
template <class Law>
void compress_walls(Run<Law>& run) {
  const DemOptions& opt = run.opt();
  Engine<Law>& engine = run.engine();
  const double dt = run.timestep().dt;
  const double speed = opt.wall_speed > 0 ? opt.wall_speed : 0.05 * opt.r_max / run.timestep().contact_time;
  const Eigen::Vector3d target_len = target_box_lengths(run.full_radii(), opt.volume_fraction);
  engine.template compute_forces<true>();
  const Eigen::Vector3d centre = 0.5 * (engine.box().lo + engine.box().hi);
  long g = 0;
  long settled = 0;
  for (;;) {
    ++g;
    bool moving = false;
    auto& wv = engine.wall_velocity();
    const Box& b = engine.box();
    const Eigen::Vector3d L = b.lengths();
    for (int w = 0; w < 6; ++w) {
      const int ax = w / 2;
      const double inward = (w & 1) ? -1.0 : 1.0;
      double v = 0;
      if (opt.pressure > 0) {
        const double area = L[(ax + 1) % 3] * L[(ax + 2) % 3];
        const double p = engine.wall_force()[w] / area;
        v = speed * std::clamp(1.0 - p / opt.pressure, -1.0, 1.0);
        moving = true;
      } else {
        const double remaining = 0.5 * (L[ax] - target_len[ax]);
        v = std::min(speed, remaining / dt);
        if (remaining > 1e-12 * target_len[ax]) moving = true;
      }
      wv[w] = inward * v;
    }
    if (!moving) break;
    run.md_step(dt, [&] {
      Box& bx = engine.box();
      for (int w = 0; w < 6; ++w) {
        const int ax = w / 2;
        if (w & 1)
          bx.hi[ax] += wv[w] * dt;
        else
          bx.lo[ax] += wv[w] * dt;
      }
    });
    const long est = opt.pressure > 0 ? 0 : g + static_cast<long>(0.5 * (L - target_len).maxCoeff() / (speed * dt));
    run.after_step("walls", g, est, false);
    if (opt.pressure > 0 && g % 100 == 0) {
      bool ok = true;
      for (int w = 0; w < 6; ++w) {
        const int ax = w / 2;
        const double area = L[(ax + 1) % 3] * L[(ax + 2) % 3];
        ok = ok && std::abs(engine.wall_force()[w] / area / opt.pressure - 1.0) < 0.02;
      }
      settled = ok ? settled + 1 : 0;
      if (settled >= 5) break;
    }
    if (run.steps() >= opt.max_steps)
      run.fail("compression did not finish within " + std::to_string(opt.max_steps) + " steps");
  }
  // Exact target box (strain mode), centred where it started.
  if (opt.pressure <= 0) {
    engine.box().lo = centre - 0.5 * target_len;
    engine.box().hi = centre + 0.5 * target_len;
  }
  engine.wall_velocity().fill(0.0);
}

// The compression of opt.protocol; the relaxation starts from its end.
template <class Law>
void compress(Run<Law>& run) {
  run.take_snapshot();
  if (run.opt().protocol == "growth")
    compress_growth(run);
  else
    compress_walls(run);
  run.end_compression();
}

}  // namespace granforce::dem
