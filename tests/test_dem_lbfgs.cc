// `--relax lbfgs` (dem/lbfgs.h): the closed-form minimum of a chain of two spheres between two
// walls, a small packing that becomes static by FIRE's criterion, and identical bytes for 1 and
// 2 threads (its dot products are fixed-order sums, dem/thread_sums.h; the whole `granforce dem`
// run with 1 and 2 threads is in tests/test_dem_threads.cc, beside FIRE's).
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/contact_law_table.h"
#include "dem/lbfgs.h"
#include "dem/make_packing.h"
#include "dem/run_control.h"
#include "src/errors.h"

using namespace granforce;
using namespace granforce::dem;

namespace {

struct Relaxed {
  BigVector<double> x, y, z;
  BigVector<long> ids;
  double epot = 0;
  long steps = 0;
  int threads = 0;
  bool converged = false;
};

// relax_lbfgs from `start` under `plan`; a run that hits --max-steps (NumericalError) still
// returns its state, so a few hundred iterations can be compared without a whole relaxation.
Relaxed relax(const RunPlan& plan, const Packing& start) {
  return with_law(start.law, [&](auto law, const auto& params) {
    Run<decltype(law)> run(plan, start, params, {});
    try {
      relax_lbfgs(run);
    } catch (const NumericalError&) {
    }
    auto& e = run.engine();
    Relaxed r;
    r.x = e.x(), r.y = e.y(), r.z = e.z();
    r.ids = e.ids();
    r.epot = e.epot();
    r.steps = run.steps();
    r.threads = e.threads();
    r.converged = run.converged();
    return r;
  });
}

}  // namespace

TEST_CASE("L-BFGS: two spheres between two walls relax to three equal overlaps (4r - L)/3", "[physics]") {
  // Spheres of radius r = 1 on the x axis of a box L = 4r - 0.03 long: with one linear stiffness
  // k for pairs and walls, force balance k δ_wall = k δ_pair = k δ_wall and 2·2r - 3δ = L give
  // δ = (4r - L)/3 = 0.01 at every contact, centres at lo + r - δ and hi - r + δ. The centres
  // share y and z, so every force is along x and the problem is one-dimensional.
  DemOptions o;
  o.particles = 2;
  o.radius_ratio = 1.0;
  o.residual = 0;  // two spheres with two contacts each are rattlers: no residual to take
  o.max_steps = 5000;
  const RunPlan plan = plan_run(o);
  Packing p = initial_packing(plan);
  const double r = 1.0, L = 4.0 * r - 0.03, delta = (4.0 * r - L) / 3.0;
  p.radii.setConstant(r);
  p.box.lo = Eigen::Vector3d(0, 0, 0);
  p.box.hi = Eigen::Vector3d(L, 4, 4);
  p.positions.col(0) << 1.2, 2, 2;  // no wall contact, overlap 0.37 with the other sphere
  p.positions.col(1) << 2.83, 2, 2;
  p.velocities.setZero();
  const Relaxed s = relax(plan, p);
  REQUIRE(s.converged);
  // Stopping rule: Ekin/Epot <= 1e-7 with v = Δx/dt0 bounds the last move by
  // dt0 · sqrt(2e-7 · Epot / m) = 2.9e-4 · sqrt(2e-7 · 15 / 4.19) = 2.4e-7 (Epot = 3 k δ²/2 = 15).
  // On this quadratic L-BFGS converges at least linearly, so the distance to the minimum is a few
  // last moves; 1e-5 (40 of them, 1e-3 of δ) passes a converged run and fails a wrong balance (a
  // wall pushing the wrong way, a missing reaction force: overlaps off by O(δ)).
  const int a = s.ids[0] == 0 ? 0 : 1, b = 1 - a;  // slots of particles 0 and 1
  CHECK(s.x[a] == Approx(r - delta).margin(1e-5));
  CHECK(s.x[b] == Approx(L - r + delta).margin(1e-5));
  CHECK(s.y[a] == 2.0);
  CHECK(s.z[b] == 2.0);
  CHECK(s.epot == Approx(3 * 0.5 * 1e5 * delta * delta).epsilon(1e-3));
}

TEST_CASE("L-BFGS: an N = 500 packing reaches Ekin/Epot <= eps and the residual bound", "[physics]") {
  DemOptions o;
  o.particles = 500;
  o.relax = "lbfgs";
  o.seed = 5;
  o.threads = 2;
  const DemResult res = make_packing(o);
  const DemStats& s = res.stats;
  CHECK(s.converged);
  CHECK(s.ekin_over_epot <= o.epsilon);
  CHECK(s.force_balance_residual <= o.residual);
  CHECK(s.volume_fraction == Approx(o.volume_fraction).epsilon(1e-9));
  CHECK(s.mean_coordination > 6.0);  // above jamming, z > 6 (isostatic)
  CHECK(s.relax == "lbfgs");
  // A fresh engine on the output packing finds the same force balance (the packing, not the run's
  // bookkeeping, is static).
  CHECK(analyse_packing(res.packing, 1).force_balance_residual <= o.residual);
}

TEST_CASE("L-BFGS: 1 and 2 threads give identical positions and energies", "[unit]") {
  // N = 8000 (a second thread only from 2 · Engine::kMinPerThread particles) on the dense lattice
  // start at ν = 0.66 with full radii (at 0.55 every overlap is gone within 102 steps), 200 steps with the lists
  // rebuilt along the way.
  DemOptions o;
  o.particles = 8000;
  o.volume_fraction = 0.66;
  o.seed = 3;
  o.max_steps = 200;
  o.relax = "lbfgs";
  RunPlan plan = plan_run(o);
  const Packing p = initial_packing(plan);
  plan.opt.threads = 1;
  const Relaxed one = relax(plan, p);
  plan.opt.threads = 2;
  const Relaxed two = relax(plan, p);
  REQUIRE(one.threads == 1);
  REQUIRE(two.threads == 2);
  CHECK(one.steps == 200);
  CHECK(one.steps == two.steps);
  CHECK(one.ids == two.ids);
  CHECK(one.x == two.x);
  CHECK(one.y == two.y);
  CHECK(one.z == two.z);
  CHECK(one.epot == two.epot);
  CHECK(one.epot > 0);
}

TEST_CASE("the option --relax names the three relaxations when given another", "[unit]") {
  DemOptions o;
  o.relax = "cg";
  try {
    validate_options(o);
    FAIL("--relax cg was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()),
               Catch::Contains("--relax") && Catch::Contains("lbfgs") && Catch::Contains("'cg'"));
  }
}

TEST_CASE("L-BFGS's fast growth holds the radii while an overlap exceeds 0.7 r_min", "[physics][slow]") {
  // N = 20 000, seed 2: the 500-step growth without the hold drives an overlap past r_min at its
  // last step (1.001 r_min, measured), which the run reports as a failure; with the hold the same
  // start reaches static. FIRE and MD keep the 2500- and 20 000-step growths without a hold
  // (dem/options.h says why), so their steps and bytes do not move. One L-BFGS run, ~20 s.
  DemOptions o;
  o.particles = 20000;
  o.relax = "lbfgs";
  o.seed = 2;
  const RunPlan plan = plan_run(o);
  CHECK(plan.growth_steps == 500);
  CHECK(plan.growth_hold == kLbfgsGrowthHold);
  RunPlan unheld = plan;
  unheld.growth_hold = 0;
  CHECK_THROWS_WITH(make_packing(unheld), Catch::Contains("beyond r_min") && Catch::Contains("at step 500"));
  const DemResult held = make_packing(plan);
  CHECK(held.stats.converged);
  CHECK(held.stats.compression_steps > plan.growth_steps);  // it did hold
  CHECK(held.stats.force_balance_residual <= o.residual);
  CHECK(held.stats.max_overlap_over_rmin < 1.0);
  for (const char* relax : {"fire", "md"}) {
    o.relax = relax;
    CHECK(plan_run(o).growth_hold == 0);
  }
}
