// Whole protocol on a small packing: it becomes static, the walls carry what the summary says,
// opposite walls balance, outputs are reproducible, bad parameters are refused up front.
#include <catch2/catch.hpp>
#include <filesystem>
#include <map>
#include <sstream>

#include "dem/lammps_import.h"
#include "dem/make_packing.h"
#include "dem/output.h"
#include "src/errors.h"
#include "src/field_csv.h"

using namespace granforce;
using namespace granforce::dem;

namespace {

DemOptions small(const std::string& relax) {
  DemOptions o;
  o.particles = 500;
  o.volume_fraction = 0.68;
  o.relax = relax;
  o.seed = 5;
  o.threads = 2;
  return o;
}

std::string csv_bytes(const WallForceField& f) {
  std::ostringstream s;
  format_field_csv(s, f);
  return s.str();
}

void check_static_packing(const DemResult& r, const DemOptions& o) {
  const DemStats& s = r.stats;
  CHECK(s.converged);
  CHECK(s.ekin_over_epot <= o.epsilon);
  CHECK(s.volume_fraction == Approx(o.volume_fraction).epsilon(1e-9));
  CHECK(s.rattlers < s.particles / 10);
  // Frictionless spheres jam isostatically, z = 6 at ν_J; above it z > 6.
  CHECK(s.mean_coordination > 6.0);
  for (int w = 0; w < 6; ++w) {
    const WallForceField& f = r.walls[w];
    REQUIRE(f.size() > 10);
    CHECK(f.provenance.parameters.at("wall") == kWallNames[w]);
    CHECK(f.forces.sum() == Approx(s.walls[w].pressure * s.walls[w].area).epsilon(1e-12));
    CHECK(static_cast<long>(f.size()) == s.walls[w].contacts);
  }
  // Static force balance: the pair forces cancel, so F(lo wall) - F(hi wall) on one axis is the
  // sum of the net particle forces along it, <= N · max|F_i| ~ N · residual · <f>.
  for (int ax = 0; ax < 3; ++ax) {
    const double f0 = s.walls[2 * ax].force, f1 = s.walls[2 * ax + 1].force;
    CHECK(std::abs(f0 - f1) <= 2.0 * s.particles * s.force_balance_residual * s.mean_contact_force + 1e-9 * f0);
  }
  // Bulk virial pressure and the wall pressure agree up to the O(r/L) wall-layer correction.
  double pw = 0;
  for (const auto& w : s.walls) pw += w.pressure / 6;
  CHECK(s.bulk_pressure == Approx(pw).epsilon(0.15));
}

}  // namespace

TEST_CASE("FIRE: N=500 packing reaches Ekin/Epot <= eps and the residual bound", "[physics]") {
  const DemOptions o = small("fire");
  const DemResult r = make_packing(o);
  check_static_packing(r, o);
  CHECK(r.stats.force_balance_residual <= o.residual);
  // The public per-packing functions reproduce the run's wall fields (history-free LSD).
  const auto again = wall_fields(r.packing, "dem", {});
  for (int w = 0; w < 6; ++w) CHECK(again[w].forces.sum() == Approx(r.walls[w].forces.sum()).epsilon(1e-12));
  const auto contacts = bulk_contacts(r.packing);
  CHECK(static_cast<long>(contacts.size()) == r.stats.bulk_contacts);
  for (const auto& c : contacts) {
    CHECK(c.i < c.j);
    CHECK(c.normal.norm() == Approx(1.0).epsilon(1e-12));
  }
}

TEST_CASE("Same seed and thread count give the same bytes", "[physics]") {
  // (Forces do not depend on the thread count, but FIRE's global sums are added per thread, so a
  // different thread count may change the last bits and, through them, the trajectory.)
  DemOptions o = small("fire");
  o.particles = 200;
  for (int threads : {1, 2}) {
    o.threads = threads;
    const DemResult a = make_packing(o);
    const DemResult b = make_packing(o);
    for (int w = 0; w < 6; ++w) CHECK(csv_bytes(a.walls[w]) == csv_bytes(b.walls[w]));
  }
  const DemResult a = make_packing(o);
  o.seed = 6;
  const DemResult d = make_packing(o);
  CHECK(csv_bytes(d.walls[0]) != csv_bytes(a.walls[0]));
}

TEST_CASE("Damped MD and the pressure protocol also reach the criterion", "[slow]") {
  DemOptions o = small("md");
  check_static_packing(make_packing(o), o);
  o.relax = "fire";
  o.protocol = "pressure";
  check_static_packing(make_packing(o), o);
}

TEST_CASE("Damped MD in a periodic slab has no centre-of-mass drift and becomes static", "[physics]") {
  // Conservation: no wall damps the in-plane momentum of a slab, so the start must carry none;
  // with it (before the fix) Ekin/Epot stalled at 1.9e-3 and the run ended at --max-steps.
  DemOptions o = small("md");
  o.particles = 0;
  o.box = {10, 10, 4};
  o.periodic_xy = true;
  o.seed = 2;
  const Packing start = initial_packing(o);
  const Eigen::VectorXd m = start.radii.array().cube();
  for (int a = 0; a < 2; ++a) {
    const double p = (start.velocities.row(a).transpose().array() * m.array()).sum();
    const double scale = (start.velocities.row(a).transpose().array().abs() * m.array()).sum();
    CHECK(std::abs(p) <= 1e-12 * scale);  // zero up to the rounding of the sums
  }
  // Damped MD's criterion is Ekin/Epot alone (as check_static_packing reads it); the walls z0 and z1
  // then balance within N times the measured residual, as in the FIRE slab below.
  const DemResult r = make_packing(o);
  const DemStats& s = r.stats;
  CHECK(s.converged);
  CHECK(s.ekin_over_epot <= o.epsilon);
  CHECK(std::abs(s.walls[4].force - s.walls[5].force) <=
        2.0 * s.particles * s.force_balance_residual * s.mean_contact_force + 1e-9 * s.walls[4].force);
}

TEST_CASE("Hysteretic and Hertz packings become static", "[physics]") {
  for (const char* law : {"hysteretic", "hertz"}) {
    DemOptions o = small("fire");
    o.particles = 300;
    o.law.law = law;
    const DemResult r = make_packing(o);
    CHECK(r.stats.converged);
    CHECK(r.stats.force_balance_residual <= o.residual);
  }
}

TEST_CASE("Periodic slab: static, load only on z0 and z1, which balance, and periodic wall fields", "[physics]") {
  DemOptions o = small("fire");
  o.particles = 0;  // from the box: 14 x 14 x 6 r_max at ν = 0.68, N = round(ν V / ((4/3) π <r³>)) = 407
  o.box = {14, 14, 6};
  o.periodic_xy = true;
  const DemResult r = make_packing(o);
  const DemStats& s = r.stats;
  CHECK(s.particles == 407);
  CHECK(s.converged);
  CHECK(s.volume_fraction == Approx(o.volume_fraction).epsilon(1e-9));
  for (int w = 0; w < 4; ++w) CHECK(s.walls[w].contacts == 0);
  for (int w = 4; w < 6; ++w) {
    REQUIRE(r.walls[w].size() > 10);
    CHECK(r.walls[w].wall.periodic);
    CHECK(r.walls[w].forces.sum() == Approx(s.walls[w].force).epsilon(1e-12));
    // The CSV carries "# periodic = true" and reads back as periodic.
    std::istringstream back(csv_bytes(r.walls[w]));
    CHECK(csv_bytes(r.walls[w]).find("# periodic = true\n") != std::string::npos);
    CHECK(parse_field_csv(back, "slab").wall.periodic);
  }
  // Force balance along z as in check_static_packing: |F(z0) - F(z1)| <= 2 N residual <f>.
  CHECK(std::abs(s.walls[4].force - s.walls[5].force) <=
        2.0 * s.particles * s.force_balance_residual * s.mean_contact_force + 1e-9 * s.walls[4].force);
  // No wall layer along x and y: fewer rattlers than a walled box of the same N would have.
  CHECK(s.rattlers < s.particles / 20);
}

TEST_CASE("Dump round trip through the LAMMPS importer gives the same wall fields", "[unit]") {
  DemOptions o = small("fire");
  o.particles = 200;
  const DemResult r = make_packing(o);
  const auto dir = std::filesystem::temp_directory_path() / "granforce-test-dem-dump";
  prepare_output_directory(dir.string());
  const std::string path = (dir / "packing.dump").string();
  write_lammps_dump(path, r.packing);
  Packing q = read_lammps_dump(path);
  q.box = r.packing.box;
  q.law = r.packing.law;
  q.seed = r.packing.seed;
  const auto a = wall_fields(r.packing, "dem", {}), b = wall_fields(q, "dem", {});
  for (int w = 0; w < 6; ++w) CHECK(csv_bytes(a[w]) == csv_bytes(b[w]));
  std::filesystem::remove_all(dir);
}

TEST_CASE("Bad parameters are rejected with a message naming the option", "[unit]") {
  auto message = [](const DemOptions& o) {
    try {
      validate_options(o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  {
    DemOptions o;
    o.particles = 1;
    CHECK_THAT(message(o), Catch::Contains("--particles"));
    CHECK_THROWS_AS(make_packing(o), InputError);
  }
  {
    DemOptions o;
    o.radius_ratio = 0.5;
    CHECK_THAT(message(o), Catch::Contains("--radius-ratio"));
  }
  for (double nu : {0.0, -0.1, 0.9, 0.95}) {
    DemOptions o;
    o.volume_fraction = nu;
    CHECK_THAT(message(o), Catch::Contains("--volume-fraction"));
  }
  {
    DemOptions o;
    o.dt = 0.01;  // t_c/50 ~ 1e-4 for k = 1e5, r_min = 0.5; the limit is ~3.2e-3
    CHECK_THAT(message(o), Catch::Contains("stability limit") && Catch::Contains("--allow-unstable"));
    o.allow_unstable = true;
    CHECK(message(o).empty());
  }
  {
    DemOptions o;
    o.law.law = "coulomb";
    CHECK_THAT(message(o), Catch::Contains("--law"));
  }
  {
    const DemOptions o;
    CHECK(message(o).empty());
  }
  CHECK_THROWS_AS(prepare_output_directory("/proc/granforce-cannot-write-here"), InputError);
}

TEST_CASE("An unstable timestep that is forced through stops with a numerical error", "[physics]") {
  DemOptions o = small("md");
  o.particles = 100;
  o.dt = 0.006;  // ~2x the stability limit
  o.allow_unstable = true;
  const auto dir = std::filesystem::temp_directory_path() / "granforce-test-dem-diverge";
  std::filesystem::create_directories(dir);
  o.failure_dump = (dir / "last-good.dump").string();
  CHECK_THROWS_AS(make_packing(o), NumericalError);
  CHECK(std::filesystem::exists(o.failure_dump));
  std::filesystem::remove_all(dir);
}

TEST_CASE("A start has its lattice vacancies at random: every lattice plane holds its share", "[unit]") {
  // 120 x 120 x 12 r_max at ν = 0.68: N = 59 844 spheres on S lattice sites;
  // and the cube of N = 20 000 on 28³ = 21 952 sites.
  // Filled in site order, the S - N vacancies all fell in the top layer's last rows, and the
  // relaxed slab kept a lateral density gradient (dem/initial_state.cc). Now the N sites are a
  // uniform random choice, so a plane of m sites holds a hypergeometric count: mean m N/S, variance
  // m (N/S)(1 - N/S)(S - m)/(S - 1). Tolerance 5 standard deviations per plane: a false failure
  // has probability 5.7e-7 per plane, about 2e-4 over the ~340 planes (fixed seed, so it either
  // always passes or never). In-order filling misses by ~20 standard deviations on the top z plane
  // and on every y plane past the 72nd.
  const bool slab = GENERATE(true, false);
  CAPTURE(slab);
  DemOptions o;
  if (slab) {
    o.box = {120, 120, 12};
    o.periodic_xy = true;
    o.particles = 0;
  } else {
    o.particles = 20000;
  }
  o.volume_fraction = 0.68;
  o.seed = 1;
  const Packing p = initial_packing(o);
  const long n = p.size();
  std::map<double, long> planes[3];
  for (long i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) ++planes[a][p.positions(a, i)];
  const double sites = static_cast<double>(planes[0].size() * planes[1].size() * planes[2].size());
  REQUIRE(sites - n > n / 100.0);  // enough vacancies for a gradient to show
  const double q = n / sites;
  for (int a = 0; a < 3; ++a) {
    const double m = sites / static_cast<double>(planes[a].size());
    const double sd = std::sqrt(m * q * (1 - q) * (sites - m) / (sites - 1));
    for (const auto& [level, count] : planes[a]) {
      CAPTURE(a, level, count, m * q, sd);
      CHECK(std::abs(static_cast<double>(count) - m * q) <= 5 * sd);
    }
  }
}

TEST_CASE("A square slab side for N spheres gives N back from its box", "[unit]") {
  // particles_for_box is N = round(ν V / ((4/3) π <r³>)) and square_side_for its inverse for an
  // L × L × T box, so the round trip is exact up to that rounding. Closed form: the main job's
  // 100 x 100 x 12 r_max slab at ν = 0.68, ratio 2, holds 0.68 · 1.2e5 / ((4/3) π 15/32) =
  // 41 558.6 -> 41 559 spheres (<r³> = 15/32 r_max³), so its side from N is 100 within the
  // rounding of N, a relative 0.5/(2 N).
  DemOptions o;
  o.volume_fraction = 0.68;
  o.box = {100, 100, 12};
  REQUIRE(particles_for_box(o) == 41559);
  CHECK(std::abs(square_side_for(41559, 12, o) - 100.0) <= 100.0 * 0.5 / (2 * 41559.0));
  for (double ratio : {1.0, 2.0, 3.0})
    for (double t : {6.0, 12.0})
      for (long n : {8000L, 100000L, 1000000L}) {
        CAPTURE(ratio, t, n);
        o.radius_ratio = ratio;
        const double side = square_side_for(n, t, o);
        o.box = {side, side, t};
        CHECK(particles_for_box(o) == n);
      }
}
