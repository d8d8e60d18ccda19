// The options of one packing and their validated, resolved form (the plan): the law's row,
// its damping and reference values, and the timestep. plan_run validates and resolves once; every
// later stage reads the plan.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "dem/contact_law_table.h"
#include "dem/packing.h"

namespace granforce::dem {

struct DemOptions {
  long particles = 8000;
  double volume_fraction = 0.68;
  double radius_ratio = 2.0;  // r_max / r_min
  double r_max = 1.0;
  double density = 1.0;
  LawSpec law;
  std::string protocol = "growth";  // growth | pressure
  std::string relax = "fire";       // md | fire | lbfgs
  std::uint64_t seed = 1;
  int threads = 1;
  double epsilon = 1e-7;   // stop when Ekin/Epot <= epsilon
  double residual = 1e-6;  // FIRE also stops only when the force-balance residual <= this
  double dt = 0;           // 0: t_c / dt_fraction of the smallest pair
  double dt_fraction = 50;
  bool allow_unstable = false;
  double skin = 0;                // Verlet skin; 0: 0.3 r_min
  long growth_steps = 0;          // 0: from the radius range, default_growth_steps() (ratio 2:
                                  //    20000 md, 2500 fire, 500 lbfgs: a quicker squeeze left FIRE fewer
                                  //    steps, 9.5-13.4 k against 18-29 k at N = 8000)
  double initial_speed = 0.05;    // random velocity components uniform in ±(this · r_max / t_c)
  double lattice_fraction = 0.1;  // growth: initial ν on the lattice (pressure: box 1/ν^(1/3) larger)
  double pressure = 0;            // pressure protocol target (0: move walls to L(ν))
  double wall_speed = 0;          // pressure protocol wall speed; 0: 0.02 r_max / t_c
  long max_steps = 20'000'000;
  std::string failure_dump;  // where the last good state goes when a run diverges ("" = nowhere)
  bool progress = true;      // progress lines on stderr
  long trace_steps = 0;      // record Ekin after each of the first trace_steps steps (bench)
  // Scene: {0, 0, 0} is the cube of N spheres. Otherwise a cuboid LX x LY x LZ in units of r_max
  // (its shape; its size gives exactly ν for the sampled radii), and particles = 0 takes N from
  // the box and ν: N = round(ν V / ((4/3) π <r³>)).
  std::array<double, 3> box = {0, 0, 0};
  bool periodic_xy = false;  // periodic along x and y, walls only at z0 and z1 (growth only)
};

// Resolved law: damping from the restitution coefficient for the smallest pair, Hertz reference
// overlap, the timestep and its stability limit (both for the smallest pair).
struct Timestep {
  double contact_time = 0;  // t_c of the smallest pair (its reference stiffness for Hertz)
  double dt = 0;
  double stability_limit = 0;  // 2/ω0 = 2 √(m*/k) of the smallest pair (velocity Verlet)
};
LawSpec resolve_law(const LawSpec& law, double r_min, double density);
Timestep timestep_for(const LawSpec& resolved, double r_min, double density, double dt_requested, double dt_fraction);

// Options validated once, with the law resolved and the timestep chosen.
struct RunPlan {
  DemOptions opt;  // as given (opt.law unresolved: what the user asked for)
  const LawEntry* row = nullptr;
  LawSpec law;  // resolved (damping, reference values)
  Timestep timestep;
  double r_min = 0;       // r_max / radius_ratio
  long growth_steps = 0;  // growth protocol: opt.growth_steps or default_growth_steps
  double growth_hold = 0;  // growth protocol: radii hold while an overlap exceeds this × r_min (0: never)
};

// Why L-BFGS's growth holds: its fast growth (500 steps at ratio 2, default_growth_steps)
// outruns the spheres' response at some seeds. At N = 20 000, seeds 2 and 3, the largest overlap
// reached 1.001 and 1.016 r_min at the last growth step, and the run failed there. A hold at
// 0.9 r_min was not enough: at fixed radii the overlaps still grew by the spheres' momentum, to
// past r_min within 100 steps (N = 8000, seed 2). At 0.7 the same seeds relax. The 2500-step growth
// before FIRE stays below 0.64 r_min at ratio 2 (ν = 0.70, N = 2000) but reaches 0.77 at ratio 3,
// so FIRE and MD keep their growth without a hold, and with it their bytes. Far above jamming
// the hold gives up (dem/protocols.h) and both growths fail alike: ratio 3, ν = 0.80, N = 4000,
// seed 1: overlap 0.356 (L-BFGS) and 0.369 (FIRE) past r_min = 0.333.
inline constexpr double kLbfgsGrowthHold = 0.7;

// Growth steps from the radius range: 2500 (FIRE), 500 (L-BFGS) or 20000 (MD) at r_max/r_min <= 2, and for a
// wider range as many more as the contact time of the largest pair grows against the smallest:
// G = G_2 · max(1, (ratio/2)^{3/2}).
//
// Why: dt is t_c/50 of the smallest pair, but the large spheres respond on their own contact time,
// t_c ∝ √m ∝ r^{3/2}, so at ratio 3 a growth of G_2 steps lasts (2/3)^{3/2} = 0.54 of the large
// pairs' contact times it lasts at ratio 2; they overshoot (measured at N = 4000, ν = 0.68, seed
// 1: overlap 0.38 > r_min at step 2400 of 2500; 3750 steps still left ν = 0.70 at 0.35 > r_min).
// Holding G in units of the largest pair's t_c keeps ratio 2 at today's numbers.
long default_growth_steps(const DemOptions& opt);
// N for a box of opt.box's lengths (units of r_max) at opt's ν and radii: V ν / ((4/3) π <r³>).
long particles_for_box(const DemOptions& opt);
// The side L (units of r_max) of a square wall such that an L × L × thickness box holds n
// particles at opt's ν and radii (the inverse of particles_for_box, before its rounding).
double square_side_for(long n, double thickness, const DemOptions& opt);
// Makes opt the periodic slab of big walls that holds about n particles: box L × L × thickness
// (L = square_side_for), periodic in x and y, particles = 0 so that N follows from the box, as
// `granforce dem --box L,L,T --periodic xy` takes it. Set ν and the radii first.
void set_slab_scene(DemOptions& opt, long n, double thickness);

// Rejects bad parameters with one message naming the option, before any work starts (throws
// InputError), and resolves the law and the timestep.
RunPlan plan_run(const DemOptions& opt);
// plan_run without keeping the plan.
void validate_options(const DemOptions& opt);

}  // namespace granforce::dem
