// The DEM engine: frictionless spheres in a box of six flat walls, one contact law.
//
// Why this shape:
// - Structure of arrays, particles re-sorted by neighbour cell at every list rebuild, so the force
//   loop streams through memory (the "spatial sorting" that makes large N fast).
// - A half Verlet list with a skin (each pair once, j > i by slot) and Newton's third law: every
//   pair is evaluated once, as LAMMPS does with `newton on`. Because slots are sorted by cell,
//   "j > i" is the half stencil: cells before i's own are never scanned at a rebuild.
// - OpenMP over chunks of rows, scheduled dynamically (the two cores of a small VM are rarely
//   equally fast). A row only reaches slots less than `span` ahead, and a chunk is at least that
//   long, so a chunk's reaction forces fall in itself (added in row order) or in the next chunk
//   (kept in the chunk's spill buffer and added after a barrier). Every sum is thus in an order
//   fixed by the list alone: forces, energies and wall loads do not depend on which thread ran
//   which chunk, nor on the thread count.
// - All buffers are sized at construction or at a list rebuild; a step allocates nothing.
// - Walls repel with the same law and parameters as pairs (reduced mass of a wall contact is m_i).
// Rotation and tangential history are absent: frictionless spheres need neither.
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "dem/contact_laws.h"
#include "dem/packing.h"

namespace granforce::dem {

template <class Law>
class Engine {
 public:
  using Params = typename Law::Params;
  static constexpr int H = Law::history_size;

  Engine(const Packing& p, const Params& params, double skin, int threads)
      : n_(static_cast<int>(p.size())), params_(params), skin_(skin), threads_(effective_threads(threads, p.size())) {
    const auto N = static_cast<std::size_t>(n_);
    for (auto* v : {&x_, &y_, &z_, &vx_, &vy_, &vz_, &fx_, &fy_, &fz_, &r_, &m_, &inv_m_, &x0_, &y0_, &z0_,
                    &r0_, &scratch_})
      v->assign(N, 0.0);
    id_.resize(N);
    order_.resize(N);
    lscratch_.resize(N);
    cell_of_.resize(N);
    nbr_count_.assign(N, 0);
    nbr_start_.assign(N + 1, 0);
    wall_hist_.assign(N * 6 * (H > 0 ? H : 0), 0.0);
    for (int i = 0; i < n_; ++i) {
      x_[i] = p.positions(0, i);
      y_[i] = p.positions(1, i);
      z_[i] = p.positions(2, i);
      vx_[i] = p.velocities(0, i);
      vy_[i] = p.velocities(1, i);
      vz_[i] = p.velocities(2, i);
      r_[i] = p.radii[i];
      m_[i] = p.density * 4.0 / 3.0 * M_PI * r_[i] * r_[i] * r_[i];
      inv_m_[i] = 1.0 / m_[i];
      id_[i] = i;
    }
    box_ = p.box;
    partial_.assign(static_cast<std::size_t>(threads_) * kPartialStride, 0.0);
    rebuild();
  }

  // ---- state access (slot order; `id(s)` is the original particle index of slot s) ----
  int size() const { return n_; }
  Box& box() { return box_; }
  const Box& box() const { return box_; }
  std::array<double, 6>& wall_velocity() { return wall_v_; }
  const Params& params() const { return params_; }
  int threads() const { return threads_; }
  long rebuilds() const { return rebuilds_; }

  std::vector<double>& x() { return x_; }
  std::vector<double>& y() { return y_; }
  std::vector<double>& z() { return z_; }
  std::vector<double>& vx() { return vx_; }
  std::vector<double>& vy() { return vy_; }
  std::vector<double>& vz() { return vz_; }
  const std::vector<double>& fx() const { return fx_; }
  const std::vector<double>& fy() const { return fy_; }
  const std::vector<double>& fz() const { return fz_; }
  std::vector<double>& radius() { return r_; }
  const std::vector<double>& mass() const { return m_; }
  const std::vector<double>& inv_mass() const { return inv_m_; }
  const std::vector<long>& ids() const { return id_; }

  // ---- results of the last compute_forces ----
  double epot() const { return epot_; }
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
    double m2 = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : m2)
    for (int i = 0; i < n_; ++i) m2 = std::max(m2, fx_[i] * fx_[i] + fy_[i] * fy_[i] + fz_[i] * fz_[i]);
    return std::sqrt(m2);
  }
  double max_overlap() const { return max_overlap_; }
  // Force each wall receives from the particles (>= 0 when pushed outward, law force incl. dashpot).
  const std::array<double, 6>& wall_force() const { return wall_force_; }

  // Computes forces, potential energy, wall forces and the largest overlap. Damping = false leaves
  // out the velocity-dependent term (FIRE minimises the elastic energy).
  template <bool Damping>
  void compute_forces() {
    const double lo0 = box_.lo.x(), lo1 = box_.lo.y(), lo2 = box_.lo.z();
    const double hi0 = box_.hi.x(), hi1 = box_.hi.y(), hi2 = box_.hi.z();
    const long span = span_, chunk = chunk_;
    const int nchunks = nchunks_;
#pragma omp parallel num_threads(threads_)
    {
      double hist_dummy[H > 0 ? H : 1] = {};
#pragma omp for schedule(dynamic, 1)
      for (int c = 0; c < nchunks; ++c) {
        const long b = c * chunk, e = std::min<long>(n_, b + chunk);
        double* spill = &spill_[static_cast<std::size_t>(c) * 3 * span];
        std::fill(spill, spill + 3 * span, 0.0);
        for (long i = b; i < e; ++i) fx_[i] = fy_[i] = fz_[i] = 0.0;
        double ep = 0, maxov = 0;
        double wf[6] = {0, 0, 0, 0, 0, 0};
        for (long i = b; i < e; ++i) {
          const double xi = x_[i], yi = y_[i], zi = z_[i], ri = r_[i];
          const double vxi = vx_[i], vyi = vy_[i], vzi = vz_[i];
          double fxi = 0, fyi = 0, fzi = 0;
          for (long k = nbr_start_[i], kend = nbr_start_[i + 1]; k < kend; ++k) {
            const int j = nbr_[k];
            const double dx = xi - x_[j], dy = yi - y_[j], dz = zi - z_[j];
            const double rs = ri + r_[j];
            const double d2 = dx * dx + dy * dy + dz * dz;
            double* hist = H > 0 ? &hist_[static_cast<std::size_t>(k) * H] : hist_dummy;
            if (d2 >= rs * rs) {
              if constexpr (H > 0) hist[0] = 0.0;
              continue;
            }
            const double d = std::sqrt(d2);
            const double inv_d = 1.0 / d;
            const double nx = dx * inv_d, ny = dy * inv_d, nz = dz * inv_d;
            const double delta = rs - d;
            double delta_dot = 0;
            if constexpr (Damping)
              delta_dot = -((vxi - vx_[j]) * nx + (vyi - vy_[j]) * ny + (vzi - vz_[j]) * nz);
            const double f = Law::force(params_, delta, delta_dot, hist);
            const double gx = f * nx, gy = f * ny, gz = f * nz;
            fxi += gx;
            fyi += gy;
            fzi += gz;
            if (j < e) {
              fx_[j] -= gx;
              fy_[j] -= gy;
              fz_[j] -= gz;
            } else {
              double* q = &spill[3 * (j - e)];
              q[0] -= gx;
              q[1] -= gy;
              q[2] -= gz;
            }
            ep += Law::energy(params_, delta, hist);
            if (delta > maxov) maxov = delta;
          }
          // Six walls: n points from the wall into the box.
          const double gap[6] = {xi - lo0, hi0 - xi, yi - lo1, hi1 - yi, zi - lo2, hi2 - zi};
          const double vel[3] = {vxi, vyi, vzi};
          double fw[3] = {0, 0, 0};
          for (int w = 0; w < 6; ++w) {
            const double delta = ri - gap[w];
            double* hist = H > 0 ? &wall_hist_[(static_cast<std::size_t>(i) * 6 + w) * H] : hist_dummy;
            if (delta <= 0) {
              if constexpr (H > 0) hist[0] = 0.0;
              continue;
            }
            const double sign = (w & 1) ? -1.0 : 1.0;
            double delta_dot = 0;
            if constexpr (Damping) delta_dot = -sign * (vel[w >> 1] - wall_v_[w]);
            const double f = Law::force(params_, delta, delta_dot, hist);
            fw[w >> 1] += sign * f;
            wf[w] += f;
            ep += Law::energy(params_, delta, hist);
            if (delta > maxov) maxov = delta;
          }
          fx_[i] += fxi + fw[0];
          fy_[i] += fyi + fw[1];
          fz_[i] += fzi + fw[2];
        }
        double* out = &chunk_scalars_[static_cast<std::size_t>(c) * kPartialStride];
        out[0] = ep;
        out[1] = maxov;
        for (int w = 0; w < 6; ++w) out[2 + w] = wf[w];
      }
      // After the barrier every chunk is done: add each chunk's spill to the next chunk's rows.
#pragma omp for schedule(dynamic, 1)
      for (int c = 1; c < nchunks; ++c) {
        const long b = c * chunk, e = std::min<long>(n_, b + span);
        const double* q = &spill_[static_cast<std::size_t>(c - 1) * 3 * span];
        for (long j = b; j < e; ++j) {
          fx_[j] += q[3 * (j - b)];
          fy_[j] += q[3 * (j - b) + 1];
          fz_[j] += q[3 * (j - b) + 2];
        }
      }
    }
    epot_ = 0;
    max_overlap_ = 0;
    wall_force_.fill(0.0);
    for (int c = 0; c < nchunks; ++c) {
      const double* in = &chunk_scalars_[static_cast<std::size_t>(c) * kPartialStride];
      epot_ += in[0];
      max_overlap_ = std::max(max_overlap_, in[1]);
      for (int w = 0; w < 6; ++w) wall_force_[w] += in[2 + w];
    }
  }

  // Σ ½ m v², summed per thread then in thread order.
  double kinetic_energy() {
#pragma omp parallel num_threads(threads_)
    {
      double e = 0;
#pragma omp for schedule(static)
      for (int i = 0; i < n_; ++i) e += m_[i] * (vx_[i] * vx_[i] + vy_[i] * vy_[i] + vz_[i] * vz_[i]);
      partial_[static_cast<std::size_t>(omp_get_thread_num()) * kPartialStride] = 0.5 * e;
    }
    double s = 0;
    for (int t = 0; t < threads_; ++t) s += partial_[static_cast<std::size_t>(t) * kPartialStride];
    return s;
  }

  // The list stays valid while no pair can have closed the skin: 2·(max displacement) + 2·(max
  // radius growth) since the last build < skin. Rebuilds (and re-sorts) when it may have.
  bool maybe_rebuild() {
    double maxd2 = 0, maxdr = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : maxd2, maxdr)
    for (int i = 0; i < n_; ++i) {
      const double dx = x_[i] - x0_[i], dy = y_[i] - y0_[i], dz = z_[i] - z0_[i];
      maxd2 = std::max(maxd2, dx * dx + dy * dy + dz * dz);
      maxdr = std::max(maxdr, r_[i] - r0_[i]);
    }
    if (2.0 * std::sqrt(maxd2) + 2.0 * maxdr < skin_) return false;
    rebuild();
    return true;
  }

  // Cell list -> spatial sort (counting sort by cell) -> half Verlet list (j > i) with cutoff
  // r_i + r_j + skin. Slots are in cell order, so cells before i's own hold only j < i.
  void rebuild() {
    ++rebuilds_;
    double rmax = 0;
    for (int i = 0; i < n_; ++i) rmax = std::max(rmax, r_[i]);
    const double cut = 2.0 * rmax + skin_;
    const Eigen::Vector3d L = box_.hi - box_.lo;
    // Cells of at least the cutoff, at most ~2 per particle (a dilute start needs no huge grid).
    int nc[3];
    const double max_cells = 2.0 * n_ + 1000.0;
    for (double h = cut;; h *= 1.1) {
      for (int a = 0; a < 3; ++a) nc[a] = std::max(1, std::min(1024, static_cast<int>(std::floor(L[a] / h))));
      if (static_cast<double>(nc[0]) * nc[1] * nc[2] <= max_cells) break;
    }
    const double cs[3] = {L[0] / nc[0], L[1] / nc[1], L[2] / nc[2]};
    const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
    cell_start_.assign(ncell + 1, 0);
    auto cell_coord = [&](double v, int a) {
      int c = static_cast<int>(std::floor((v - box_.lo[a]) / cs[a]));
      return std::clamp(c, 0, nc[a] - 1);
    };
    for (int i = 0; i < n_; ++i) {
      const int cx = cell_coord(x_[i], 0), cy = cell_coord(y_[i], 1), cz = cell_coord(z_[i], 2);
      cell_of_[i] = (static_cast<long>(cz) * nc[1] + cy) * nc[0] + cx;
      ++cell_start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
    {
      std::vector<long>& fill = cell_fill_;
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
      for (int i = 0; i < n_; ++i) order_[fill[cell_of_[i]]++] = i;  // new slot -> old slot
    }
    // Carry per-contact history across the rebuild by particle ids (history laws only).
    std::unordered_map<std::uint64_t, double> old_hist;
    if constexpr (H > 0) {
      if (!nbr_.empty())
        for (int i = 0; i < n_; ++i)
          for (long k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
            const double h = hist_[static_cast<std::size_t>(k) * H];
            if (h > 0) old_hist[pair_key(id_[i], id_[nbr_[k]])] = h;
          }
      permute(wall_hist_, 6 * H);
    }
    for (auto* v : {&x_, &y_, &z_, &vx_, &vy_, &vz_, &fx_, &fy_, &fz_, &r_, &m_, &inv_m_}) permute(*v, 1);
    for (int s = 0; s < n_; ++s) lscratch_[s] = id_[order_[s]];
    id_.swap(lscratch_);
    for (int s = 0; s < n_; ++s) lscratch_[s] = cell_of_[order_[s]];
    cell_of_.swap(lscratch_);

    // Build the half list; grow the per-particle capacity if a particle overflows. Slots are in
    // cell order, so the three cells (cx-1..cx+1, cy', cz') of one stencil row are one contiguous
    // range of slots: nine ranges per particle instead of 27 cells, and of those only the rows
    // after i's own (and the rest of its own row) hold j > i.
    for (;;) {
      nbr_scratch_.resize(static_cast<std::size_t>(n_) * cap_);
      int overflow = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : overflow)
      for (int i = 0; i < n_; ++i) {
        const long c = cell_of_[i];
        const int cx = static_cast<int>(c % nc[0]), cy = static_cast<int>((c / nc[0]) % nc[1]),
                  cz = static_cast<int>(c / (static_cast<long>(nc[0]) * nc[1]));
        const double xi = x_[i], yi = y_[i], zi = z_[i], ri = r_[i];
        const int x_lo = std::max(0, cx - 1), x_hi = std::min(nc[0] - 1, cx + 1);
        int cnt = 0;
        int* nb = &nbr_scratch_[static_cast<std::size_t>(i) * cap_];
        const int last = cap_ - 1;
        for (int ez = cz; ez <= std::min(nc[2] - 1, cz + 1); ++ez)
          for (int ey = ez == cz ? cy : std::max(0, cy - 1); ey <= std::min(nc[1] - 1, cy + 1); ++ey) {
            const long row = (static_cast<long>(ez) * nc[1] + ey) * nc[0];
            const long j0 = ez == cz && ey == cy ? i + 1 : cell_start_[row + x_lo];
            const long j1 = cell_start_[row + x_hi + 1];
            for (long j = j0; j < j1; ++j) {
              const double dx = xi - x_[j], dy = yi - y_[j], dz = zi - z_[j];
              const double rc = ri + r_[j] + skin_;
              // Branch-free append: the spare slot is overwritten unless the pair is kept.
              nb[std::min(cnt, last)] = static_cast<int>(j);
              cnt += dx * dx + dy * dy + dz * dz < rc * rc ? 1 : 0;
            }
          }
        nbr_count_[i] = cnt;
        overflow = std::max(overflow, cnt);
      }
      if (overflow < cap_) break;  // the branch-free append needs one spare slot
      cap_ = overflow + 16;
    }
    // Packed rows (CSR): the force loop then streams through the list.
    nbr_start_[0] = 0;
    for (int i = 0; i < n_; ++i) nbr_start_[i + 1] = nbr_start_[i] + nbr_count_[i];
    nbr_.resize(static_cast<std::size_t>(nbr_start_[n_]));
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int i = 0; i < n_; ++i)
      std::copy_n(nbr_scratch_.data() + static_cast<std::size_t>(i) * cap_, nbr_count_[i], nbr_.data() + nbr_start_[i]);
    // Chunks for compute_forces: at least `span` rows each (see the header), about 8 per thread
    // at most, and a fixed function of the list alone.
    long span = 1;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : span)
    for (int i = 0; i < n_; ++i)
      for (long k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) span = std::max<long>(span, nbr_[k] - i + 1);
    span_ = span;
    chunk_ = std::max<long>(span_, (n_ + kMaxChunks - 1) / kMaxChunks);
    nchunks_ = static_cast<int>((n_ + chunk_ - 1) / chunk_);
    spill_.resize(static_cast<std::size_t>(nchunks_) * 3 * span_);
    chunk_scalars_.resize(static_cast<std::size_t>(nchunks_) * kPartialStride);
    if constexpr (H > 0) {
      hist_.assign(nbr_.size() * H, 0.0);
      if (!old_hist.empty())
        for (int i = 0; i < n_; ++i)
          for (long k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
            auto it = old_hist.find(pair_key(id_[i], id_[nbr_[k]]));
            if (it != old_hist.end()) hist_[static_cast<std::size_t>(k) * H] = it->second;
          }
    }
    x0_ = x_;
    y0_ = y_;
    z0_ = z_;
    r0_ = r_;
  }

  // Every pair in the list with overlap > 0 (i < j by slot), for contacts/rattlers/analysis.
  template <class Visit>
  void for_each_contact(Visit&& visit) const {
    double hist_dummy[H > 0 ? H : 1] = {};
    for (int i = 0; i < n_; ++i)
      for (long k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
        const int j = nbr_[k];
        const double dx = x_[i] - x_[j], dy = y_[i] - y_[j], dz = z_[i] - z_[j];
        const double rs = r_[i] + r_[j];
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 >= rs * rs) continue;
        const double* h = H > 0 ? &hist_[static_cast<std::size_t>(k) * H] : hist_dummy;
        double hcopy[H > 0 ? H : 1];
        std::copy(h, h + (H > 0 ? H : 1), hcopy);
        const double d = std::sqrt(d2);
        const double f = Law::force(params_, rs - d, 0.0, hcopy);  // elastic part (static state)
        visit(i, j, d, rs - d, f);
      }
  }

  // Each particle-wall contact: (slot, wall index, overlap, elastic force).
  template <class Visit>
  void for_each_wall_contact(Visit&& visit) const {
    double hist_dummy[H > 0 ? H : 1] = {};
    for (int i = 0; i < n_; ++i) {
      const double gap[6] = {x_[i] - box_.lo.x(), box_.hi.x() - x_[i], y_[i] - box_.lo.y(),
                             box_.hi.y() - y_[i], z_[i] - box_.lo.z(), box_.hi.z() - z_[i]};
      for (int w = 0; w < 6; ++w) {
        const double delta = r_[i] - gap[w];
        if (delta <= 0) continue;
        const double* h = H > 0 ? &wall_hist_[(static_cast<std::size_t>(i) * 6 + w) * H] : hist_dummy;
        double hcopy[H > 0 ? H : 1];
        std::copy(h, h + (H > 0 ? H : 1), hcopy);
        visit(i, w, delta, Law::force(params_, delta, 0.0, hcopy));
      }
    }
  }

  // Neighbour pairs (i < j, by original id) whose centres are closer than r_i + r_j + skin: the
  // list's coverage, compared with a brute-force search in the tests.
  std::vector<std::pair<long, long>> listed_pairs() const {
    std::vector<std::pair<long, long>> out;
    for (int i = 0; i < n_; ++i)
      for (long k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
        const long a = id_[i], b = id_[nbr_[k]];
        out.emplace_back(std::min(a, b), std::max(a, b));
      }
    std::sort(out.begin(), out.end());
    return out;
  }

  double skin() const { return skin_; }

  // Threads actually used: at most one per kMinPerThread particles, since a step has several
  // parallel loops and their barriers cost more than a small loop's work (a deterministic
  // function of the requested count and N, so same inputs still give the same bytes).
  static constexpr long kMinPerThread = 4000;
  static int effective_threads(int requested, long n) {
    const long cap = std::max(1L, n / kMinPerThread);
    return static_cast<int>(std::max(1L, std::min(static_cast<long>(requested), cap)));
  }

 private:
  static constexpr std::size_t kPartialStride = 16;  // 8 used; padded against false sharing
  static constexpr long kMaxChunks = 64;              // independent of the thread count

  static std::uint64_t pair_key(long a, long b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
  }

  // v[new slot] = v[order_[new slot]], `width` values per particle.
  void permute(std::vector<double>& v, int width) {
    if (width == 1) {
      for (int s = 0; s < n_; ++s) scratch_[s] = v[order_[s]];
      v.swap(scratch_);
      return;
    }
    std::vector<double> tmp(v.size());
    for (int s = 0; s < n_; ++s)
      for (int q = 0; q < width; ++q)
        tmp[static_cast<std::size_t>(s) * width + q] = v[static_cast<std::size_t>(order_[s]) * width + q];
    v.swap(tmp);
  }

  int n_;
  Params params_;
  double skin_;
  int threads_;
  Box box_;
  std::array<double, 6> wall_v_{};
  std::vector<double> x_, y_, z_, vx_, vy_, vz_, fx_, fy_, fz_, r_, m_, inv_m_;
  std::vector<double> x0_, y0_, z0_, r0_, scratch_;
  std::vector<long> id_, lscratch_, cell_of_, cell_start_, cell_fill_;
  std::vector<int> order_;
  std::vector<int> nbr_, nbr_count_, nbr_scratch_;  // nbr_: row i is [nbr_start_[i], nbr_start_[i+1])
  std::vector<long> nbr_start_;
  int cap_ = 32;
  std::vector<double> hist_, wall_hist_;
  std::vector<double> partial_;
  long span_ = 1, chunk_ = 1;  // rows reach at most span_ - 1 slots ahead; chunk_ >= span_ rows
  int nchunks_ = 1;
  std::vector<double> spill_;          // per chunk: reaction forces on the next span_ slots
  std::vector<double> chunk_scalars_;  // per chunk: energy, max overlap, six wall forces
  double epot_ = 0, max_overlap_ = 0;
  std::array<double, 6> wall_force_{};
  long rebuilds_ = 0;
};

}  // namespace granforce::dem
