// The seeded start of a packing (declared in dem/make_packing.h): radii uniform in
// [r_min, r_max] (stream 0), a lattice with its vacancies at random (stream 2), velocity components
// uniform in ±v0 (stream 1).
#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>
#include <cstdint>

#include "dem/make_packing.h"
#include "src/rng.h"

namespace granforce::dem {

namespace {

// Why: in a slab periodic along x and y no wall touches the in-plane motion, so the start's
// centre-of-mass velocity along x and y is conserved and damped MD drifts for ever with Ekin/Epot
// stuck above ε (measured: 0.00186 at --box 10,10,4 --relax md). FIRE does not need it (its
// restarts zero every velocity) and keeps its bytes; MD removes the mass-weighted mean velocity
// along the periodic axes, which leaves the same packing up to a shift along x and y.
void remove_periodic_drift(Packing& p) {
  double m = 0, px = 0, py = 0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const double mi = p.radii[i] * p.radii[i] * p.radii[i];  // the density and 4π/3 cancel
    m += mi;
    px += mi * p.velocities(0, i);
    py += mi * p.velocities(1, i);
  }
  p.velocities.row(0).array() -= px / m;
  p.velocities.row(1).array() -= py / m;
}

// The occupied sites of a lattice of S >= N sites: a uniform random choice of N of them
// (selection sampling, Knuth's Algorithm S, on stream 2), visited in site order, so particle i
// sits at the i-th chosen site. Why: filled in site order, the S − N vacancies all sat in the top
// layer (its last rows), and the growth turned that into a density gradient that outlived the
// relaxation (a 120 × 120 × 12 slab's walls: mean force in sixths along y from 1.03 down to 0.93
// of the mean, on both walls), which the cell analysis then read as correlation; evenly spaced
// vacancies (site ⌊i S/N⌋) could line up in columns when S/(S − N) is near a divisor of a side.
// At S = N (the 20³ = 8000 cube) every site is taken, as before.
template <class Place>
void for_each_occupied_site(long sites, long n, std::uint64_t seed, Place&& place) {
  Rng site_rng = make_stream(seed, 2);
  long site = -1;
  for (long i = 0; i < n; ++i) {
    // Next site, kept with probability (spheres left) / (sites left): exactly n sites in all.
    do ++site;
    while (!(uniform01(site_rng) * static_cast<double>(sites - site) < static_cast<double>(n - i)));
    place(i, site);
  }
}

// The cuboid scene (--box): lengths of opt.box's shape scaled to volume L³ (exactly ν for the
// sampled radii), an nx x ny x nz lattice with nx ny nz >= N cells of near-equal sides, its sites
// chosen as above, then the same velocity stream as the cube.
Packing in_cuboid(const RunPlan& plan, Packing p, double L) {
  const DemOptions& opt = plan.opt;
  const long N = opt.particles;
  const Eigen::Vector3d shape(opt.box[0], opt.box[1], opt.box[2]);
  const Eigen::Vector3d len = shape * (L / std::cbrt(shape.prod()));
  const double a0 = std::cbrt(len.prod() / static_cast<double>(N));
  long nc[3];
  for (int q = 0; q < 3; ++q) nc[q] = std::max(1L, static_cast<long>(std::floor(len[q] / a0)));
  while (nc[0] * nc[1] * nc[2] < N) {  // refine the axis with the widest spacing
    int w = 0;
    for (int q = 1; q < 3; ++q)
      if (len[q] / static_cast<double>(nc[q]) > len[w] / static_cast<double>(nc[w])) w = q;
    ++nc[w];
  }
  p.box.lo = Eigen::Vector3d::Zero();
  p.box.hi = len;
  p.box.periodic_xy = opt.periodic_xy;
  p.positions.resize(3, N);
  p.velocities.resize(3, N);
  const double v0 = opt.initial_speed * opt.r_max / plan.timestep.contact_time;
  Rng vel_rng = make_stream(opt.seed, 1);
  boost::random::uniform_real_distribution<double> uv(-v0, v0);
  for_each_occupied_site(nc[0] * nc[1] * nc[2], N, opt.seed, [&](long i, long site) {
    const long ix = site % nc[0], iy = (site / nc[0]) % nc[1], iz = site / (nc[0] * nc[1]);
    p.positions.col(i) << (static_cast<double>(ix) + 0.5) * len[0] / static_cast<double>(nc[0]),
        (static_cast<double>(iy) + 0.5) * len[1] / static_cast<double>(nc[1]),
        (static_cast<double>(iz) + 0.5) * len[2] / static_cast<double>(nc[2]);
    const double a0v = uv(vel_rng), a1 = uv(vel_rng), a2 = uv(vel_rng);
    p.velocities.col(i) << a0v, a1, a2;
  });
  return p;
}

}  // namespace

Packing initial_packing(const RunPlan& plan) {
  const DemOptions& opt = plan.opt;
  const long N = opt.particles;
  const double r_min = plan.r_min;
  Packing p;
  p.law = plan.law;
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
  if (opt.box[0] > 0) {
    p = in_cuboid(plan, std::move(p), L);
    if (p.box.periodic_xy && opt.relax == "md") remove_periodic_drift(p);
    return p;
  }
  const long side = static_cast<long>(std::ceil(std::cbrt(static_cast<double>(N)) - 1e-9));
  double Lbox = L;
  if (opt.protocol == "pressure") {
    Lbox = L * std::cbrt(opt.volume_fraction / opt.lattice_fraction);
    Lbox = std::max(Lbox, static_cast<double>(side) * 2.0 * opt.r_max * 1.05);
  }
  const double a = Lbox / static_cast<double>(side);
  p.box.lo = Eigen::Vector3d::Zero();
  p.box.hi = Eigen::Vector3d(Lbox, Lbox, Lbox);
  p.box.periodic_xy = opt.periodic_xy;
  p.positions.resize(3, N);
  p.velocities.resize(3, N);
  const double v0 = opt.initial_speed * opt.r_max / plan.timestep.contact_time;
  Rng vel_rng = make_stream(opt.seed, 1);
  boost::random::uniform_real_distribution<double> uv(-v0, v0);
  for_each_occupied_site(side * side * side, N, opt.seed, [&](long i, long site) {
    const long ix = site % side, iy = (site / side) % side, iz = site / (side * side);
    p.positions.col(i) << (static_cast<double>(ix) + 0.5) * a, (static_cast<double>(iy) + 0.5) * a,
        (static_cast<double>(iz) + 0.5) * a;
    const double a0 = uv(vel_rng), a1 = uv(vel_rng), a2 = uv(vel_rng);
    p.velocities.col(i) << a0, a1, a2;
  });
  if (p.box.periodic_xy && opt.relax == "md") remove_periodic_drift(p);
  return p;
}

Packing initial_packing(const DemOptions& opt) { return initial_packing(plan_run(opt)); }

}  // namespace granforce::dem
