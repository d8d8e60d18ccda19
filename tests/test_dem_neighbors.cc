// The neighbour structure (cell list + Verlet list with skin + spatial sorting) against brute force.
#include <catch2/catch.hpp>
#include <set>

#include "dem/engine.h"
#include "dem/packing.h"
#include "src/rng.h"

using namespace granforce;
using namespace granforce::dem;

namespace {

// Random spheres in a box; a quarter of them pushed onto faces, edges and corners of the box.
Packing random_config(int n, double L, std::uint64_t seed) {
  Rng rng = make_stream(seed, 0);
  Packing p;
  p.positions.resize(3, n);
  p.velocities = Eigen::Matrix3Xd::Zero(3, n);
  p.radii.resize(n);
  p.box.hi = Eigen::Vector3d(L, 0.7 * L, 1.3 * L);
  for (int i = 0; i < n; ++i) {
    p.radii[i] = 0.5 + 0.5 * uniform01(rng);
    for (int a = 0; a < 3; ++a) {
      double u = uniform01(rng);
      if (i % 4 == 0 && a != i % 3) u = uniform01(rng) < 0.5 ? 0.0 : 1.0;  // on a face/edge/corner
      p.positions(a, i) = p.box.lo[a] + u * (p.box.hi[a] - p.box.lo[a]);
    }
  }
  return p;
}

std::vector<std::pair<long, long>> brute_pairs(const Packing& p, double skin) {
  std::vector<std::pair<long, long>> out;
  for (long i = 0; i < p.size(); ++i)
    for (long j = i + 1; j < p.size(); ++j) {
      const double rc = p.radii[i] + p.radii[j] + skin;
      if ((p.positions.col(i) - p.positions.col(j)).squaredNorm() < rc * rc) out.emplace_back(i, j);
    }
  return out;
}

// Every centre moved by uniform(-skin/10, skin/10) per component, then a rebuild where the
// accumulated motion requires it.
void drift(Engine<LinearSpringDashpot>& e, Rng& rng, double skin) {
  for (int s = 0; s < e.size(); ++s) {
    e.x()[s] += (uniform01(rng) - 0.5) * 0.2 * skin;
    e.y()[s] += (uniform01(rng) - 0.5) * 0.2 * skin;
    e.z()[s] += (uniform01(rng) - 0.5) * 0.2 * skin;
  }
  e.maybe_rebuild();
}

}  // namespace

TEST_CASE("Verlet list holds exactly the brute-force pairs, box edges included", "[unit]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (int threads : {1, 2}) {
      const Packing p = random_config(600, 12.0, seed);
      const double skin = 0.2;
      Engine<LinearSpringDashpot> e(p, {1e5, 0}, skin, threads);
      CHECK(e.listed_pairs() == brute_pairs(p, skin));
    }
  }
}

TEST_CASE("Contacts found through a stale list match brute force while the skin holds", "[unit]") {
  const double skin = 0.3;
  Packing p = random_config(500, 10.0, 7);
  Engine<LinearSpringDashpot> e(p, {1e5, 0}, skin, 2);
  Rng rng = make_stream(7, 1);
  long rebuilds_before = e.rebuilds();
  // Ten rounds of random moves of at most skin/10 per component (uniform in ±skin/10) each; the engine rebuilds only
  // when the accumulated motion requires it.
  for (int round = 0; round < 10; ++round) {
    drift(e, rng, skin);
    std::set<std::pair<long, long>> from_list;
    e.for_each_contact([&](int i, int j, double, double, double) {
      long a = e.ids()[i], b = e.ids()[j];
      if (a > b) std::swap(a, b);
      from_list.insert({a, b});
    });
    Packing now = p;
    for (int s = 0; s < e.size(); ++s) now.positions.col(e.ids()[s]) << e.x()[s], e.y()[s], e.z()[s];
    const auto brute = brute_pairs(now, 0.0);
    CHECK(from_list == std::set<std::pair<long, long>>(brute.begin(), brute.end()));
  }
  CHECK(e.rebuilds() > rebuilds_before);  // the moves did force at least one rebuild
}

TEST_CASE("Periodic in x and y: the list holds exactly the minimum-image brute-force pairs", "[unit]") {
  for (std::uint64_t seed : {1u, 2u}) {
    for (int threads : {1, 2}) {
      Packing p = random_config(600, 12.0, seed);
      p.box.periodic_xy = true;
      const double skin = 0.2;
      std::vector<std::pair<long, long>> brute;
      long across = 0;  // pairs that touch only through the periodic boundary
      const MinimumImage mi(p.box);
      for (long i = 0; i < p.size(); ++i)
        for (long j = i + 1; j < p.size(); ++j) {
          double dx = p.positions(0, i) - p.positions(0, j), dy = p.positions(1, i) - p.positions(1, j);
          const double raw2 = dx * dx + dy * dy;
          mi.wrap(dx, dy);
          const double dz = p.positions(2, i) - p.positions(2, j);
          const double rc = p.radii[i] + p.radii[j] + skin;
          if (dx * dx + dy * dy + dz * dz < rc * rc) {
            brute.emplace_back(i, j);
            if (raw2 + dz * dz >= rc * rc) ++across;
          }
        }
      Engine<LinearSpringDashpot> e(p, {1e5, 0}, skin, threads);
      CHECK(across > 20);  // the test exercises the wrap
      CHECK(e.listed_pairs() == brute);
    }
  }
}

// The force loop takes the minimum image only in rows that may cross a periodic face
// (NeighbourList::row_shifted); every other row takes the direct difference. Checked against a
// brute-force sum over all minimum-image pairs, while the centres drift across the faces between
// rebuilds (the engine wraps them back only at a rebuild). Tolerance: each force is a sum of at
// most ~30 terms of at most k · 2 r_max = 2e5 (random centres overlap deeply) in an order other
// than the brute force's, so the rounding is below 30 · 2e5 · 2⁻⁵² ≈ 1.3e-9; 1e-6 is 750 times
// that. A wrong image loses a whole contact force k δ, within 1e-6 only for δ < 1e-11.
TEST_CASE("Periodic forces equal the brute-force minimum-image sum, the centres drifting across the faces", "[unit]") {
  const double skin = 0.3, k = 1e5;
  Packing p = random_config(600, 12.0, 11);
  p.box.periodic_xy = true;
  for (int threads : {1, 2}) {
    Engine<LinearSpringDashpot> e(p, {k, 0}, skin, threads);
    Rng rng = make_stream(11, 2);
    const MinimumImage mi(p.box);
    long shifted_rows = 0, across = 0;  // rows marked; touching pairs whose direct distance does not touch
    for (int round = 0; round < 12; ++round) {
      drift(e, rng, skin);
      e.compute_forces<false>();
      const int n = e.size();
      for (int s = 0; s < n; ++s) shifted_rows += e.list_row_shifted(s) ? 1 : 0;
      std::vector<double> f(3 * static_cast<std::size_t>(n), 0.0);
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          double dx = e.x()[i] - e.x()[j], dy = e.y()[i] - e.y()[j];
          const double raw2 = dx * dx + dy * dy;
          mi.wrap(dx, dy);
          const double dz = e.z()[i] - e.z()[j];
          const double d = std::sqrt(dx * dx + dy * dy + dz * dz), rs = e.radius()[i] + e.radius()[j];
          if (d >= rs) continue;
          if (raw2 + dz * dz >= rs * rs) ++across;
          const double fn = k * (rs - d) / d;
          f[3 * i] += fn * dx, f[3 * i + 1] += fn * dy, f[3 * i + 2] += fn * dz;
          f[3 * j] -= fn * dx, f[3 * j + 1] -= fn * dy, f[3 * j + 2] -= fn * dz;
        }
        const double lo = e.z()[i] - p.box.lo.z(), hi = p.box.hi.z() - e.z()[i];
        if (lo < e.radius()[i]) f[3 * i + 2] += k * (e.radius()[i] - lo);
        if (hi < e.radius()[i]) f[3 * i + 2] -= k * (e.radius()[i] - hi);
      }
      for (int i = 0; i < n; ++i) {
        CHECK(std::abs(e.fx()[i] - f[3 * i]) < 1e-6);
        CHECK(std::abs(e.fy()[i] - f[3 * i + 1]) < 1e-6);
        CHECK(std::abs(e.fz()[i] - f[3 * i + 2]) < 1e-6);
      }
    }
    // Both paths are exercised: rows through a face and rows without, and contacts through a face.
    CHECK(shifted_rows > 0);
    CHECK(shifted_rows < 12L * e.size());
    CHECK(across > 20);
  }
}
