#include "dem/options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "src/errors.h"
#include "src/text.h"

namespace granforce::dem {

namespace {

double sphere_mass(double r, double density) { return density * 4.0 / 3.0 * M_PI * r * r * r; }

// Reduced mass of the smallest pair: the timestep and the damping are set for it.
double smallest_pair_mass(double r_min, double density) { return 0.5 * sphere_mass(r_min, density); }

}  // namespace

const LawEntry& law_row(const std::string& name) {
  if (const LawEntry* e = find_law(name)) return *e;
  throw InputError("--law: unknown contact law '" + name + "' (" + law_names() + ")");
}

LawSpec resolve_law(const LawSpec& law, double r_min, double density) {
  LawSpec s = law;
  law_row(s.law).resolve(s, r_min, smallest_pair_mass(r_min, density));
  return s;
}

// The timestep rule of every row: t_c of the linearised contact (reference_stiffness,
// linear_damping) for the smallest pair; dt = t_c / dt_fraction unless given.
Timestep timestep_for(const LawSpec& s, double r_min, double density, double dt_requested, double dt_fraction) {
  const LawEntry& row = law_row(s.law);
  const double m_eff = smallest_pair_mass(r_min, density);
  const double k = row.reference_stiffness(s);
  Timestep t;
  t.contact_time = lsd_contact_time(k, row.linear_damping(s), m_eff);
  if (!std::isfinite(t.contact_time)) t.contact_time = M_PI * std::sqrt(m_eff / k);  // overdamped
  t.stability_limit = 2.0 * std::sqrt(m_eff / k);
  t.dt = dt_requested > 0 ? dt_requested : t.contact_time / dt_fraction;
  return t;
}

namespace {
// (4/3) π <r³> of radii uniform in [r_min, r_max]: <r³> = (r_max⁴ - r_min⁴) / (4 (r_max - r_min)).
double mean_sphere_volume(const DemOptions& o) {
  const double r1 = o.r_max, r0 = o.r_max / o.radius_ratio;
  const double r3 = o.radius_ratio == 1.0 ? r1 * r1 * r1 : (r1 * r1 * r1 * r1 - r0 * r0 * r0 * r0) / (4.0 * (r1 - r0));
  return 4.0 / 3.0 * M_PI * r3;
}
}  // namespace

long particles_for_box(const DemOptions& o) {
  const double r1 = o.r_max;
  const double V = o.box[0] * o.box[1] * o.box[2] * r1 * r1 * r1;
  return std::lround(o.volume_fraction * V / mean_sphere_volume(o));
}

double square_side_for(long n, double thickness, const DemOptions& o) {
  const double r1 = o.r_max;
  return std::sqrt(static_cast<double>(n) * mean_sphere_volume(o) / (o.volume_fraction * thickness * r1 * r1 * r1));
}

void set_slab_scene(DemOptions& o, long n, double thickness) {
  const double side = square_side_for(n, thickness, o);
  o.box = {side, side, thickness};
  o.periodic_xy = true;
  o.particles = 0;
}

RunPlan plan_run(const DemOptions& given) {
  auto bad = [](const std::string& m) { throw InputError(m); };
  DemOptions o = given;
  const bool has_box = o.box[0] != 0 || o.box[1] != 0 || o.box[2] != 0;
  if (has_box) {
    for (double l : o.box)
      if (!(l > 0) || !std::isfinite(l)) bad("--box: LX,LY,LZ must be three lengths > 0 (units of --r-max)");
    if (o.protocol != "growth") bad("--box: only with --protocol growth");
    if (o.periodic_xy && (o.box[0] < 7 || o.box[1] < 7))
      bad("--box: a periodic length must be at least 7 r_max (three neighbour cells of 2 r_max + skin)");
    if (o.particles == 0 && std::isfinite(o.radius_ratio) && o.radius_ratio >= 1.0 && o.volume_fraction > 0 &&
        o.volume_fraction < 0.9)
      o.particles = particles_for_box(o);
  }
  if (o.periodic_xy && o.protocol != "growth") bad("--periodic: only with --protocol growth");
  if (o.particles < 2) bad("--particles: need N >= 2, got " + std::to_string(o.particles));
  if (o.particles > 50'000'000)
    bad("--particles: N = " + std::to_string(o.particles) +
        " is beyond this code's range (use LAMMPS and `granforce import lammps`)");
  if (!(o.radius_ratio >= 1.0) || !std::isfinite(o.radius_ratio))
    bad("--radius-ratio: r_max/r_min must be >= 1, got " + display(o.radius_ratio, 4));
  if (!(o.volume_fraction > 0.0 && o.volume_fraction < 0.9))
    bad("--volume-fraction: ν must lie in (0, 0.9), got " + display(o.volume_fraction, 4));
  if (!(o.r_max > 0) || !std::isfinite(o.r_max)) bad("--r-max: must be > 0");
  if (!(o.density > 0)) bad("--density: must be > 0");
  if (o.protocol != "growth" && o.protocol != "pressure")
    bad("--protocol: '" + o.protocol + "' is neither growth nor pressure");
  if (o.relax != "md" && o.relax != "fire" && o.relax != "lbfgs")
    bad("--relax: '" + o.relax + "' is none of md, fire, lbfgs");
  const LawEntry& row = law_row(o.law.law);
  if (const std::string m = row.check(o.law); !m.empty()) bad(m);
  if (o.law.gamma < 0 && !(o.law.restitution > 0 && o.law.restitution <= 1))
    bad("--restitution: must lie in (0, 1], got " + display(o.law.restitution, 4));
  if (o.threads < 1) bad("--threads: must be >= 1");
  if (!(o.epsilon > 0)) bad("--epsilon: must be > 0");
  if (o.dt < 0 || !(o.dt_fraction > 0)) bad("--dt: must be > 0");
  if (!(o.lattice_fraction > 0 && o.lattice_fraction <= 0.3)) bad("--lattice-fraction: must lie in (0, 0.3]");
  if (o.lattice_fraction >= o.volume_fraction)
    bad("--volume-fraction: must exceed the initial lattice fraction " + display(o.lattice_fraction, 4));
  if (o.pressure < 0) bad("--pressure: must be >= 0");
  if (o.max_steps < 1) bad("--max-steps: must be >= 1");
  if (o.protocol == "growth" && o.growth_steps > o.max_steps)
    bad("--growth-steps " + std::to_string(o.growth_steps) + ": more than --max-steps " + std::to_string(o.max_steps));
  RunPlan plan;
  plan.opt = o;
  plan.row = &row;
  plan.r_min = o.r_max / o.radius_ratio;
  plan.law = resolve_law(o.law, plan.r_min, o.density);
  plan.growth_steps = o.growth_steps > 0 ? o.growth_steps : default_growth_steps(o);
  plan.growth_hold = o.relax == "lbfgs" ? kLbfgsGrowthHold : 0;
  plan.timestep = timestep_for(plan.law, plan.r_min, o.density, o.dt, o.dt_fraction);
  const Timestep& ts = plan.timestep;
  if (ts.dt > ts.stability_limit && !o.allow_unstable)
    bad("--dt: " + display(ts.dt, 4) +
        " exceeds the velocity-Verlet stability limit 2/ω0 = 2√(m*/k) = " + display(ts.stability_limit, 4) +
        " of the smallest pair (t_c = " + display(ts.contact_time, 4) + "); use --allow-unstable to cross it");
  return plan;
}

void validate_options(const DemOptions& opt) { (void)plan_run(opt); }

long default_growth_steps(const DemOptions& o) {
  const double base = o.relax == "md" ? 20000 : o.relax == "lbfgs" ? 500 : 2500;
  return std::lround(base * std::max(1.0, std::pow(o.radius_ratio / 2.0, 1.5)));
}

}  // namespace granforce::dem
