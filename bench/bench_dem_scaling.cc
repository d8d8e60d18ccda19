// DEM scaling bench (issue 11): steps and wall time to a static packing against N, and the
// force-loop throughput with 1 and 2 threads, all in one run.
//   build/bin/bench_dem_scaling [--scale] [--threads T] [--seed S] [--relax md|fire|lbfgs]
//     [--sizes N1,N2,...] [--slab-thickness T]
//   build/bin/bench_dem_scaling --rate-only N [--steps K] [--slab LX,LY,LZ]   (throughput alone, on
//     a packing of N relaxed only to Ekin/Epot <= 1e-3: a quick measurement, and the one to
//     profile; --slab makes it a box of that shape, periodic in x and y, N = 0 taking N from it)
// Default sizes N = 8000, 20000, 100000 (--sizes replaces them); --scale adds 10^6. Scene: the
// `granforce dem` defaults (cube, ratio 2, ν = 0.68, LSD, growth + FIRE; --relax picks the
// relaxation). --slab-thickness T makes each size a periodic slab instead, the scene of big walls
// (`granforce dem --box L,L,T --periodic xy`): thickness T r_max, the square side L that holds
// about N (dem/options.h square_side_for), N then following from the box. Goals read as ratios
// within this run:
//   t(1e5)/t(8000) <= 20, steps(1e5) <= 2e4, steps growing no faster than ~N^(1/3),
//   rate(2 threads) >= 2e7 particle-steps/s for N >= 1e5, efficiency rate2/(2 rate1) >= 0.8.
// Throughput: 300 velocity-Verlet steps (with list rebuilds as they fall) on the static packing
// of the largest N run, with thermal noise of 1e-3 r_max/t_c, for 1 and 2 threads.
#include <omp.h>
#include <sys/resource.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "dem/contact_law_table.h"
#include "dem/engine.h"
#include "dem/integrators.h"
#include "dem/make_packing.h"
#include "src/rng.h"
#include "src/text.h"

using namespace granforce;
using namespace granforce::dem;

namespace {

// Peak resident set size of this process so far, in MB (Linux reports ru_maxrss in kB).
double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// The 1-minute load average (the machine is shared: every timing is read against it).
double load_average() {
  double l = -1;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1;
    std::fclose(f);
  }
  return l;
}

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Particle-steps per second of `steps` MD steps on packing p with `threads` threads.
double md_rate(const Packing& p, int threads, int steps, double dt) {
  return with_law(p.law, [&](auto law, const auto& params) {
    Engine<decltype(law)> e(p, params, 0.3 * p.radii.minCoeff(), threads);
    e.template compute_forces<true>();
    velocity_verlet_step(e, dt);  // warm-up
    const double t0 = now_s();
    for (int s = 0; s < steps; ++s) velocity_verlet_step(e, dt);
    return static_cast<double>(steps) * static_cast<double>(p.size()) / (now_s() - t0);
  });
}

// Throughput on a static packing, thermalised a little so that lists get rebuilt: 1 thread, 2
// threads, 1 thread again (the machine is shared: the two 1-thread runs bracket the 2-thread one).
void print_rates(Packing p, double dt, std::uint64_t seed, int steps) {
  Rng rng = make_stream(seed, 7);
  const double v0 = 1e-3 * p.radii.maxCoeff() / (50 * dt);
  for (Eigen::Index i = 0; i < p.size(); ++i)
    p.velocities.col(i) << v0 * (uniform01(rng) - 0.5), v0 * (uniform01(rng) - 0.5), v0 * (uniform01(rng) - 0.5);
  const double r1 = md_rate(p, 1, steps, dt), r2 = md_rate(p, 2, steps, dt), r1b = md_rate(p, 1, steps, dt);
  const double r1m = std::max(r1, r1b);
  std::printf(
      "MD throughput at N = %ld (%d steps): 1 thread %.3g and %.3g, 2 threads %.3g particle-steps/s (goal >= 2e7), "
      "efficiency %.2f against the faster 1-thread run (goal >= 0.8); load average %.1f\n",
      static_cast<long>(p.size()), steps, r1, r1b, r2, r2 / (2 * r1m), load_average());
}

}  // namespace

int main(int argc, char** argv) {
  bool scale = false;
  long rate_only = 0;
  int rate_steps = 300;
  int threads = 2;
  std::uint64_t seed = 1;
  std::string relax = "fire";
  std::vector<long> sizes;
  std::array<double, 3> slab = {0, 0, 0};
  double slab_thickness = 0;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--scale"))
      scale = true;
    else if (!std::strcmp(argv[a], "--threads") && a + 1 < argc)
      threads = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--rate-only") && a + 1 < argc)
      rate_only = std::atol(argv[++a]);
    else if (!std::strcmp(argv[a], "--steps") && a + 1 < argc)
      rate_steps = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--seed") && a + 1 < argc)
      seed = std::strtoull(argv[++a], nullptr, 10);
    else if (!std::strcmp(argv[a], "--slab") && a + 1 < argc) {
      // Three positive numbers by src/text.h's strict parse.
      std::string_view rest(argv[++a]);
      bool ok = true;
      for (int k = 0; k < 3 && ok; ++k) {
        const std::size_t comma = k < 2 ? rest.find(',') : std::string_view::npos;
        const auto v = parse_finite(rest.substr(0, comma));
        ok = v && *v > 0 && (k == 2 || comma != std::string_view::npos);
        if (ok) slab[k] = *v;
        rest = ok && k < 2 ? rest.substr(comma + 1) : std::string_view();
      }
      if (!ok) {
        std::fprintf(stderr, "bench_dem_scaling: --slab: expected LX,LY,LZ (three positive numbers), got '%s'\n",
                     argv[a]);
        return 2;
      }
    } else if (!std::strcmp(argv[a], "--slab-thickness") && a + 1 < argc) {
      const auto v = parse_finite(argv[++a]);
      if (!v || !(*v > 0)) {
        std::fprintf(stderr, "bench_dem_scaling: --slab-thickness: expected a length > 0 (units of r_max), got '%s'\n",
                     argv[a]);
        return 2;
      }
      slab_thickness = *v;
    } else if (!std::strcmp(argv[a], "--relax") && a + 1 < argc)
      relax = argv[++a];
    else if (!std::strcmp(argv[a], "--sizes") && a + 1 < argc) {
      for (char* t = std::strtok(argv[++a], ","); t; t = std::strtok(nullptr, ",")) sizes.push_back(std::atol(t));
    } else {
      std::fprintf(stderr,
                   "bench_dem_scaling: unknown argument '%s' (--scale, --threads T, --seed S, --relax md|fire|lbfgs, "
                   "--sizes N1,N2,..., --slab-thickness T, --rate-only N, --steps K, --slab LX,LY,LZ)\n",
                   argv[a]);
      return 2;
    }
  }
  if (rate_only > 0 || slab[0] > 0) {
    DemOptions o;
    o.particles = rate_only;
    if (slab[0] > 0) {
      o.box = slab;
      o.periodic_xy = true;
    }
    o.seed = seed;
    o.threads = threads;
    o.epsilon = 1e-3;
    o.residual = 0;
    const double t0 = now_s();
    DemResult r = make_packing(o);
    std::printf("# packing N = %ld%s (Ekin/Epot <= 1e-3): %ld steps, %.1f s, peak RSS %.0f MB\n",
                static_cast<long>(r.packing.size()), o.periodic_xy ? ", periodic slab" : "", r.stats.steps,
                now_s() - t0, peak_rss_mb());
    print_rates(r.packing, r.stats.dt, seed, rate_steps);
    return 0;
  }
  if (sizes.empty()) sizes = {8000, 20000, 100000};
  if (scale) sizes.push_back(1000000);
  for (long n : sizes)
    if (n < 2) {
      std::fprintf(stderr, "bench_dem_scaling: --sizes: every N must be >= 2\n");
      return 2;
    }
  // Every size's scene, checked before any work starts (a thin slab's side must reach 7 r_max).
  std::vector<DemOptions> scenes;
  for (long n : sizes) {
    DemOptions o;
    o.particles = n;
    o.seed = seed;
    o.threads = threads;
    o.relax = relax;
    if (slab_thickness > 0) set_slab_scene(o, n, slab_thickness);
    try {
      validate_options(o);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_dem_scaling: N = %ld: %s\n", n, e.what());
      return 2;
    }
    scenes.push_back(o);
  }
  const std::string scene = slab_thickness > 0 ? "periodic slab L x L x " + display(slab_thickness, 4) + " r_max" : "cube";
  std::printf(
      "# bench_dem_scaling: %s, ratio 2, nu = 0.68, LSD, growth + --relax %s, seed %llu, %d threads, load average "
      "%.1f\n",
      scene.c_str(), relax.c_str(), static_cast<unsigned long long>(seed), threads, load_average());
  std::printf("%10s %10s %10s %12s %14s %10s %12s %12s\n", "N", "steps", "seconds", "steps/N^1/3", "part-steps/s",
              "Ekin/Epot", "residual", "peak RSS MB");
  std::vector<double> times, steps, made;  // made: the N each run had (a slab's follows from its box)
  Packing last;
  double dt_last = 0;
  for (const DemOptions& o : scenes) {
    const double t0 = now_s();
    DemResult r;
    try {
      r = make_packing(o);
    } catch (const std::exception& e) {  // a numerical failure: named, and no goal is read from a partial run
      std::fprintf(stderr, "bench_dem_scaling: N = %ld: %s\n", sizes[static_cast<std::size_t>(&o - scenes.data())],
                   e.what());
      return 1;
    }
    const double t = now_s() - t0;
    times.push_back(t);
    steps.push_back(static_cast<double>(r.stats.steps));
    const long n_made = static_cast<long>(r.packing.size());
    made.push_back(static_cast<double>(n_made));
    std::printf("%10ld %10ld %10.2f %12.1f %14.3g %10.2g %12.2g %12.0f\n", n_made, r.stats.steps, t,
                static_cast<double>(r.stats.steps) / std::cbrt(static_cast<double>(n_made)),
                r.stats.particle_steps_per_second, r.stats.ekin_over_epot, r.stats.force_balance_residual,
                peak_rss_mb());
    std::fflush(stdout);
    last = r.packing;
    dt_last = r.stats.dt;
  }
  // The goals, where this run has the sizes they name.
  auto at = [&](long n) {
    for (std::size_t q = 0; q < sizes.size(); ++q)
      if (sizes[q] == n) return static_cast<int>(q);
    return -1;
  };
  const int i8 = at(8000), i5 = at(100000);
  if (i8 >= 0 && i5 >= 0) {
    const double ratio = times[i5] / times[i8];
    std::printf("t(1e5)/t(8000) = %.2f (goal <= 20): %s\n", ratio, ratio <= 20 ? "met" : "NOT met");
  }
  if (i5 >= 0)
    std::printf("steps(1e5) = %.0f (goal <= 20000): %s\n", steps[i5], steps[i5] <= 20000 ? "met" : "NOT met");
  if (sizes.size() >= 2) {
    const double expo = std::log(steps.back() / steps[0]) / std::log(made.back() / made[0]);
    std::printf("steps ~ N^%.2f from %.0f to %.0f (goal <= ~0.33): %s\n", expo, made[0], made.back(),
                expo <= 0.4 ? "met" : "NOT met");
  }

  print_rates(last, dt_last, seed, 300);
  return 0;
}
