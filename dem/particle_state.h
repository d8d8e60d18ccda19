// Particle state of the engine in structure-of-arrays form, in slot order: slot s holds the
// particle with original index id[s]. The neighbour list re-sorts slots by cell at each rebuild
// (dem/neighbour_list.h), so the force loop streams through memory.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "dem/packing.h"

namespace granforce::dem {

struct ParticleState {
  std::vector<double> x, y, z, vx, vy, vz, fx, fy, fz, r, m, inv_m;
  std::vector<long> id;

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

  // v[new slot] = v[order[new slot]] for every array.
  void permute(const std::vector<int>& order) {
    const int n = size();
    scratch_.resize(static_cast<std::size_t>(n));
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &r, &m, &inv_m}) {
      for (int s = 0; s < n; ++s) scratch_[s] = (*v)[order[s]];
      v->swap(scratch_);
    }
    lscratch_.resize(static_cast<std::size_t>(n));
    for (int s = 0; s < n; ++s) lscratch_[s] = id[order[s]];
    id.swap(lscratch_);
  }

 private:
  std::vector<double> scratch_;
  std::vector<long> lscratch_;
};

}  // namespace granforce::dem
