// The DEM engine: frictionless spheres in a box of six flat walls, one contact law. It composes
// the particle state (dem/particle_state.h), the law-independent neighbour list
// (dem/neighbour_list.h) and the law's force loop (dem/contact_loop.h); integrators
// (dem/integrators.h, dem/fire.h) move it.
//
// All buffers are sized at construction or at a list rebuild; a step allocates nothing.
// Rotation and tangential history are absent: frictionless spheres need neither.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "dem/contact_laws.h"
#include "dem/contact_loop.h"
#include "dem/neighbour_list.h"
#include "dem/packing.h"
#include "dem/particle_state.h"
#include "dem/thread_sums.h"

namespace granforce::dem {

template <class Law>
class Engine {
 public:
  using Params = typename Law::Params;

  Engine(const Packing& p, const Params& params, double skin, int threads)
      : threads_(effective_threads(threads, p.size())),
        state_(p),
        list_(state_.size(), skin, threads_),
        loop_(params, state_.size()),
        sums_(threads_),
        box_(p.box) {
    rebuild();
  }

  // ---- state access (slot order; `ids()[s]` is the original particle index of slot s) ----
  int size() const { return state_.size(); }
  Box& box() { return box_; }
  const Box& box() const { return box_; }
  std::array<double, 6>& wall_velocity() { return wall_v_; }
  const Params& params() const { return loop_.params(); }
  int threads() const { return threads_; }
  long rebuilds() const { return list_.builds(); }
  double skin() const { return list_.skin(); }
  const ParticleState& state() const { return state_; }
  ThreadSums& sums() { return sums_; }

  BigVector<double>& x() { return state_.x; }
  BigVector<double>& y() { return state_.y; }
  BigVector<double>& z() { return state_.z; }
  BigVector<double>& vx() { return state_.vx; }
  BigVector<double>& vy() { return state_.vy; }
  BigVector<double>& vz() { return state_.vz; }
  const BigVector<double>& fx() const { return state_.fx; }
  const BigVector<double>& fy() const { return state_.fy; }
  const BigVector<double>& fz() const { return state_.fz; }
  BigVector<double>& radius() { return state_.r; }
  const BigVector<double>& radius() const { return state_.r; }
  const BigVector<double>& mass() const { return state_.m; }
  const BigVector<double>& inv_mass() const { return state_.inv_m; }
  const BigVector<long>& ids() const { return state_.id; }

  // ---- results of the last compute_forces ----
  double epot() const { return loop_.epot(); }
  double max_overlap() const { return loop_.max_overlap(); }
  // Force each wall receives from the particles (>= 0 when pushed outward, law force incl. dashpot).
  const std::array<double, 6>& wall_force() const { return loop_.wall_force(); }

  // Mean elastic force over all contacts, pairs and walls, rattlers included: the scale of a cheap
  // convergence bound, computed on demand (one pass over the list, outside the force loop).
  double mean_contact_force() const {
    double sum = 0;
    long count = 0;
    for_each_contact([&](int, int, double, double, double f) { sum += f, ++count; });
    for_each_wall_contact([&](int, int, double, double f) { sum += f, ++count; });
    return count > 0 ? sum / static_cast<double>(count) : 0.0;
  }
  // max_i |F_i| over all particles.
  double max_net_force() const {
    const auto& fx = state_.fx;
    const auto& fy = state_.fy;
    const auto& fz = state_.fz;
    double m2 = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : m2)
    for (int i = 0; i < size(); ++i) m2 = std::max(m2, fx[i] * fx[i] + fy[i] * fy[i] + fz[i] * fz[i]);
    return std::sqrt(m2);
  }

  // Forces, potential energy, wall forces and the largest overlap (dem/contact_loop.h).
  template <bool Damping>
  void compute_forces() {
    loop_.template compute<Damping>(state_, list_, box_, wall_v_, threads_);
  }

  // Σ ½ m v² (dem/thread_sums.h).
  double kinetic_energy() {
    const auto& s = state_;
    const auto e = sums_.template sum<1>(size(), [&](int i, double* acc) {
      acc[0] += s.m[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    });
    return 0.5 * e[0];
  }

  // Rebuilds (and re-sorts) when some pair may have closed the skin.
  bool maybe_rebuild() {
    if (!list_.stale(state_)) return false;
    rebuild();
    return true;
  }

  // Cell list -> spatial sort -> half Verlet list, history carried by particle ids.
  void rebuild() {
    if (box_.periodic_xy) wrap_into_box();
    const std::vector<int>& order = list_.sort(state_, box_);
    loop_.save_history(state_, list_, order);
    state_.permute(order, threads_);
    list_.build(state_, box_);
    loop_.on_rebuild(state_, list_);
  }

  // Every pair in the list with overlap > 0 (i < j by slot): visit(i, j, distance, overlap, force).
  template <class Visit>
  void for_each_contact(Visit&& visit) const {
    loop_.for_each_contact(state_, list_, box_, visit);
  }
  // Each particle-wall contact: visit(slot, wall index, overlap, elastic force).
  template <class Visit>
  void for_each_wall_contact(Visit&& visit) const {
    loop_.for_each_wall_contact(state_, box_, visit);
  }

  // Whether slot s's row of the list may cross a periodic face (NeighbourList::row_shifted).
  bool list_row_shifted(int s) const { return list_.row_shifted()[s] != 0; }

  // Neighbour pairs (i < j, by original id) whose centres are closer than r_i + r_j + skin.
  std::vector<std::pair<long, long>> listed_pairs() const { return list_.listed_pairs(state_.id); }

  // Threads actually used: at most one per kMinPerThread particles, since a step has several
  // parallel loops and their barriers cost more than a small loop's work (a deterministic
  // function of the requested count and N, so same inputs still give the same bytes).
  static constexpr long kMinPerThread = 4000;
  static int effective_threads(int requested, long n) {
    const long cap = std::max(1L, n / kMinPerThread);
    return static_cast<int>(std::max(1L, std::min(static_cast<long>(requested), cap)));
  }

 private:
  // Centres back into [lo, hi) along the periodic axes (only at a rebuild: between rebuilds the
  // minimum image covers a centre that has drifted out).
  void wrap_into_box() {
    const double lx = box_.hi.x() - box_.lo.x(), ly = box_.hi.y() - box_.lo.y();
    const int n = size();
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int i = 0; i < n; ++i) {
      state_.x[i] -= lx * std::floor((state_.x[i] - box_.lo.x()) / lx);
      state_.y[i] -= ly * std::floor((state_.y[i] - box_.lo.y()) / ly);
    }
  }

  int threads_;
  ParticleState state_;
  NeighbourList list_;
  ContactLoop<Law> loop_;
  ThreadSums sums_;
  Box box_;
  std::array<double, 6> wall_v_{};
};

}  // namespace granforce::dem
