// The engine's results do not depend on the thread count: every sum (forces, reactions, energies,
// wall loads, the minimisers' global sums) is added in an order fixed by the neighbour list and the slot
// blocks (dem/contact_loop.h, dem/thread_sums.h), so 1 and 2 threads give identical bits, not
// merely close ones. The comparisons are therefore exact (==), not to a tolerance.
#include <array>
#include <catch2/catch.hpp>
#include <vector>

#include "dem/contact_law_table.h"
#include "dem/engine.h"
#include "dem/integrators.h"
#include "dem/make_packing.h"

using namespace granforce;
using namespace granforce::dem;

namespace {

// The lattice start of `granforce dem` at ν = 0.55 with full radii: overlapping neighbours, so
// every pair path of the force loop runs, and the start's random velocities make lists go stale.
Packing dense_start(long n) {
  DemOptions o;
  o.particles = n;
  o.volume_fraction = 0.55;
  o.seed = 3;
  return initial_packing(o);
}
// The same in a slab 60 × 60 × 12 r_max, periodic in x and y (N = 12 100): the wrap list's pairs
// (dem/neighbour_list.h) run too.
Packing periodic_slab_start() {
  DemOptions o;
  o.box = {60, 60, 12};
  o.periodic_xy = true;
  o.volume_fraction = 0.55;
  o.seed = 3;
  return initial_packing(o);
}

struct Trajectory {
  BigVector<double> x, y, z, vx, fx;
  BigVector<long> ids;
  double epot = 0, ekin = 0;
  std::array<double, 6> walls{};
  long rebuilds = 0;
  int threads = 0;
};

Trajectory run_md(const Packing& p, int threads, int steps) {
  return with_law(p.law, [&](auto law, const auto& params) {
    Engine<decltype(law)> e(p, params, 0.3 * p.radii.minCoeff(), threads);
    const double dt = 1e-4;
    e.template compute_forces<true>();
    for (int s = 0; s < steps; ++s) velocity_verlet_step(e, dt);
    Trajectory t;
    t.x = e.x(), t.y = e.y(), t.z = e.z(), t.vx = e.vx(), t.fx = e.fx();
    t.ids = e.ids();
    t.epot = e.epot();
    t.ekin = e.kinetic_energy();
    t.walls = e.wall_force();
    t.rebuilds = e.rebuilds();
    t.threads = e.threads();
    return t;
  });
}

}  // namespace

TEST_CASE("1 and 2 threads: identical positions, forces, energies and wall loads after MD with rebuilds", "[unit]") {
  // N = 8000: the engine uses a second thread only from 2 · Engine::kMinPerThread particles.
  const bool periodic = GENERATE(false, true);
  CAPTURE(periodic);
  const Packing p = periodic ? periodic_slab_start() : dense_start(8000);
  REQUIRE(p.box.periodic_xy == periodic);
  const Trajectory one = run_md(p, 1, 60), two = run_md(p, 2, 60);
  REQUIRE(one.threads == 1);
  REQUIRE(two.threads == 2);
  CHECK(one.rebuilds > 1);  // the lists were rebuilt (and the slots re-sorted) along the way
  CHECK(one.rebuilds == two.rebuilds);
  CHECK(one.ids == two.ids);
  CHECK(one.x == two.x);
  CHECK(one.y == two.y);
  CHECK(one.z == two.z);
  CHECK(one.vx == two.vx);
  CHECK(one.fx == two.fx);
  CHECK(one.epot == two.epot);
  CHECK(one.ekin == two.ekin);
  CHECK(one.walls == two.walls);
  CHECK(one.epot > 0);
}

TEST_CASE("1 and 2 threads: `granforce dem` at N = 8000 gives the same steps and wall fields", "[slow]") {
  // Both minimisers (`--relax fire`, the default, and `--relax lbfgs`, whose dot products are
  // fixed-order sums by particle id). The wall CSVs differ only in their `threads` metadata field.
  for (const char* relax : {"fire", "lbfgs"}) {
    INFO("--relax " << relax);
    DemOptions o;
    o.particles = 8000;
    o.seed = 1;
    o.relax = relax;
    o.progress = false;
    o.threads = 1;
    const DemResult a = make_packing(o);
    o.threads = 2;
    const DemResult b = make_packing(o);
    REQUIRE(a.stats.converged);
    CHECK(a.stats.relax == relax);
    CHECK(a.stats.steps == b.stats.steps);
    CHECK(a.stats.epot == b.stats.epot);
    for (int w = 0; w < 6; ++w) {
      CHECK(a.walls[w].forces == b.walls[w].forces);
      CHECK(a.walls[w].positions == b.walls[w].positions);
    }
    CHECK(a.packing.positions == b.packing.positions);
  }
}
