// Particle state of the engine in structure-of-arrays form, in slot order: slot s holds the
// particle with original index id[s]. The neighbour list re-sorts slots by cell at each rebuild
// (dem/neighbour_list.h), so the force loop streams through memory.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "dem/big_vector.h"
#include "dem/packing.h"

namespace granforce::dem {

struct ParticleState {
  BigVector<double> x, y, z, vx, vy, vz, fx, fy, fz, r, m, inv_m;
  BigVector<long> id;

  int size() const { return static_cast<int>(r.size()); }

  // From a packing: positions, velocities, radii, masses of density p.density, ids = indices.
  explicit ParticleState(const Packing& p) {
    const auto n = static_cast<std::size_t>(p.size());
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &r, &m, &inv_m}) v->assign(n, 0.0);
    id.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      x[i] = p.positions(0, c);
      y[i] = p.positions(1, c);
      z[i] = p.positions(2, c);
      vx[i] = p.velocities(0, c);
      vy[i] = p.velocities(1, c);
      vz[i] = p.velocities(2, c);
      r[i] = p.radii[c];
      m[i] = p.density * 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i];
      inv_m[i] = 1.0 / m[i];
      id[i] = static_cast<long>(i);
    }
  }

  // v[new slot] = v[order[new slot]] for every array, on `threads` threads (a copy: the same
  // bytes on any count). At N = 10⁶ the 13 arrays are 104 MB, moved at every rebuild.
  void permute(const std::vector<int>& order, int threads) {
    const int n = size();
    scratch_.resize(static_cast<std::size_t>(n));
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &r, &m, &inv_m}) {
      const double* from = v->data();
      double* to = scratch_.data();
#pragma omp parallel for num_threads(threads) schedule(static)
      for (int s = 0; s < n; ++s) to[s] = from[order[s]];
      v->swap(scratch_);
    }
    lscratch_.resize(static_cast<std::size_t>(n));
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int s = 0; s < n; ++s) lscratch_[s] = id[order[s]];
    id.swap(lscratch_);
  }

 private:
  BigVector<double> scratch_;
  BigVector<long> lscratch_;
};

}  // namespace granforce::dem
