// The force loop of one contact law over the neighbour list and the six walls (HOOMD's
// PotentialPair<evaluator>: the law is a template parameter, so there is no virtual call per
// contact).
//
// Why this shape:
// - One pair-geometry and one wall-geometry helper hold the distances, so the force loop and the
//   visitors (analysis, extraction) measure contacts the same way.
// - OpenMP over the neighbour list's chunks of rows, scheduled dynamically (the two cores of a
//   small VM are rarely equally fast). A row only reaches slots less than `span` ahead and a chunk
//   is at least that long, so a chunk's reaction forces fall in itself (added in row order) or in
//   the next chunk (kept in the chunk's spill buffer and added after a barrier). Every sum is thus
//   in an order fixed by the list alone: forces, energies and wall loads do not depend on which
//   thread ran which chunk, nor on the thread count.
// - A periodic box's wrap pairs (dem/neighbour_list.h) are in both particles' wrap rows: each side
//   adds its own force and half the pair's energy, and writes nothing to the other, so they too
//   are summed in list order.
// - Walls repel with the same law and parameters as pairs (reduced mass of a wall contact is m_i).
// - Per-contact history (Law::history_size values) is kept per list entry and per particle-wall
//   pair, and carried across rebuilds by particle ids.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "dem/neighbour_list.h"
#include "dem/packing.h"
#include "dem/particle_state.h"

namespace granforce::dem {

// Separation of slots i and j: the vector from j to i (minimum image along periodic axes) and the
// contact distance r_i + r_j.
struct PairGap {
  double dx, dy, dz, d2, rs;
  bool touching() const { return d2 < rs * rs; }
};
template <bool Periodic>
inline PairGap pair_gap(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                        const double* __restrict r, const MinimumImage& mi, long i, long j) {
  double dx = x[i] - x[j], dy = y[i] - y[j];
  if constexpr (Periodic) mi.wrap_near(dx, dy);  // the engine's centres: within 1.5 periods
  const double dz = z[i] - z[j];
  return {dx, dy, dz, dx * dx + dy * dy + dz * dz, r[i] + r[j]};
}
template <bool Periodic>
inline PairGap pair_gap(const ParticleState& s, const MinimumImage& mi, long i, long j) {
  return pair_gap<Periodic>(s.x.data(), s.y.data(), s.z.data(), s.r.data(), mi, i, j);
}
inline PairGap pair_gap(const ParticleState& s, const MinimumImage& mi, long i, long j) {
  return mi.periodic ? pair_gap<true>(s, mi, i, j) : pair_gap<false>(s, mi, i, j);
}

// Distance of a centre from each wall (x0, x1, y0, y1, z0, z1), measured into the box; wall w
// pushes along +axis (w even) or -axis (w odd). A periodic box has no x and y walls: their gaps
// are infinite.
inline void wall_gaps(double xi, double yi, double zi, const Box& b, double gap[6]) {
  if (b.periodic_xy) {
    gap[0] = gap[1] = gap[2] = gap[3] = INFINITY;
  } else {
    gap[0] = xi - b.lo.x();
    gap[1] = b.hi.x() - xi;
    gap[2] = yi - b.lo.y();
    gap[3] = b.hi.y() - yi;
  }
  gap[4] = zi - b.lo.z();
  gap[5] = b.hi.z() - zi;
}

template <class Law>
class ContactLoop {
 public:
  using Params = typename Law::Params;
  static constexpr int H = Law::history_size;

  ContactLoop(const Params& params, int n)
      : params_(params), wall_hist_(static_cast<std::size_t>(n) * 6 * (H > 0 ? H : 0), 0.0) {}

  const Params& params() const { return params_; }
  double epot() const { return epot_; }
  double max_overlap() const { return max_overlap_; }
  const std::array<double, 6>& wall_force() const { return wall_force_; }

  // Before the state is permuted at a rebuild: remembers the history of the old list by ids.
  void save_history(const ParticleState& s, const NeighbourList& list, const std::vector<int>& order) {
    if constexpr (H > 0) {
      old_hist_.clear();
      if (!list.empty())
        for_each_entry(list, s.size(), [&](int i, int j, long k, bool wrap) {
          // A wrap pair is in both rows, with the same value.
          const double h = (wrap ? wrap_hist_ : hist_)[static_cast<std::size_t>(k) * H];
          if (h > 0) old_hist_[pair_key(s.id[i], s.id[j])] = h;
        });
      const int n = s.size();
      std::vector<double> tmp(wall_hist_.size());
      for (int q = 0; q < n; ++q)
        for (int w = 0; w < 6 * H; ++w)
          tmp[static_cast<std::size_t>(q) * 6 * H + w] = wall_hist_[static_cast<std::size_t>(order[q]) * 6 * H + w];
      wall_hist_.swap(tmp);
    } else {
      (void)s, (void)list, (void)order;
    }
  }
  // After the list is built: buffers for its chunks, history restored on the new entries.
  void on_rebuild(const ParticleState& s, const NeighbourList& list) {
    spill_.resize(static_cast<std::size_t>(list.chunks()) * 3 * list.span());
    chunk_scalars_.resize(static_cast<std::size_t>(list.chunks()) * kScalars);
    if constexpr (H > 0) {
      hist_.assign(list.entries() * H, 0.0);
      wrap_hist_.assign(list.wrap_entries() * H, 0.0);
      if (!old_hist_.empty())
        for_each_entry(list, s.size(), [&](int i, int j, long k, bool wrap) {
          auto it = old_hist_.find(pair_key(s.id[i], s.id[j]));
          if (it != old_hist_.end()) (wrap ? wrap_hist_ : hist_)[static_cast<std::size_t>(k) * H] = it->second;
        });
      old_hist_.clear();
    }
  }

  // Forces, potential energy, wall forces and the largest overlap. Damping = false leaves out the
  // velocity-dependent term (FIRE minimises the elastic energy).
  template <bool Damping>
  void compute(ParticleState& s, const NeighbourList& list, const Box& box, const std::array<double, 6>& wall_v,
               int threads) {
    if (box.periodic_xy)
      compute<Damping, true>(s, list, box, wall_v, threads);
    else
      compute<Damping, false>(s, list, box, wall_v, threads);
  }
  template <bool Damping, bool Periodic>
  void compute(ParticleState& s, const NeighbourList& list, const Box& box, const std::array<double, 6>& wall_v,
               int threads) {
    const MinimumImage mi(box);
    const int n = s.size();
    const long span = list.span(), chunk = list.chunk();
    const int nchunks = list.chunks();
    // Raw, non-aliasing pointers: stores into the force arrays would otherwise make the compiler
    // reload i's coordinates and the list's row bounds after every pair.
    double* __restrict fx_ = s.fx.data();
    double* __restrict fy_ = s.fy.data();
    double* __restrict fz_ = s.fz.data();
    const double* __restrict px = s.x.data();
    const double* __restrict py = s.y.data();
    const double* __restrict pz = s.z.data();
    const double* __restrict pr = s.r.data();
    const double* __restrict pvx = s.vx.data();
    const double* __restrict pvy = s.vy.data();
    const double* __restrict pvz = s.vz.data();
    const long* __restrict row = list.rows();
    const int* __restrict nbr = list.neighbours();
    const long* __restrict wrow = list.wrap_rows();
    const int* __restrict wnbr = list.wrap_neighbours();
    const unsigned char* __restrict shifted = list.row_shifted();
#pragma omp parallel num_threads(threads)
    {
      double hist_dummy[H > 0 ? H : 1] = {};
#pragma omp for schedule(dynamic, 1)
      for (int c = 0; c < nchunks; ++c) {
        const long b = c * chunk, e = std::min<long>(n, b + chunk);
        double* spill = &spill_[static_cast<std::size_t>(c) * 3 * span];
        std::fill(spill, spill + 3 * span, 0.0);
        for (long i = b; i < e; ++i) fx_[i] = fy_[i] = fz_[i] = 0.0;
        double ep = 0, maxov = 0;
        double wf[6] = {0, 0, 0, 0, 0, 0};
        for (long i = b; i < e; ++i) {
          const double xi = px[i], yi = py[i], zi = pz[i], ri = pr[i];
          const double vxi = pvx[i], vyi = pvy[i], vzi = pvz[i];
          double fxi = 0, fyi = 0, fzi = 0;
          // The contact of i and j, if they touch: force on i (gx, gy, gz) and the pair's energy;
          // `image` is std::true_type where the pair may need the minimum image.
          auto contact = [&](auto image, int j, double* hist, double& gx, double& gy, double& gz, double& energy) {
            const PairGap g = pair_gap<decltype(image)::value>(px, py, pz, pr, mi, i, j);
            if (!g.touching()) {
              if constexpr (H > 0) hist[0] = 0.0;
              return false;
            }
            const double d = std::sqrt(g.d2);
            const double inv_d = 1.0 / d;
            const double nx = g.dx * inv_d, ny = g.dy * inv_d, nz = g.dz * inv_d;
            const double delta = g.rs - d;
            double delta_dot = 0;
            if constexpr (Damping) delta_dot = -((vxi - pvx[j]) * nx + (vyi - pvy[j]) * ny + (vzi - pvz[j]) * nz);
            const double f = Law::force(params_, delta, delta_dot, hist);
            gx = f * nx, gy = f * ny, gz = f * nz;
            energy = Law::energy(params_, delta, hist);
            if (delta > maxov) maxov = delta;
            return true;
          };
          auto half_row = [&](auto image) {
            for (long k = row[i], kend = row[i + 1]; k < kend; ++k) {
              const int j = nbr[k];
              double gx, gy, gz, energy;
              if (!contact(image, j, H > 0 ? &hist_[static_cast<std::size_t>(k) * H] : hist_dummy, gx, gy, gz, energy))
                continue;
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
              ep += energy;
            }
          };
          // The minimum image only in rows that may cross a periodic face (NeighbourList::row_shifted):
          // the same distances, without its selects in the other rows.
          if (Periodic && shifted[i])
            half_row(std::true_type{});
          else
            half_row(std::false_type{});
          if constexpr (Periodic)
            for (long k = wrow[i], kend = wrow[i + 1]; k < kend; ++k) {  // i's own side only
              double gx, gy, gz, energy;
              if (!contact(std::true_type{}, wnbr[k], H > 0 ? &wrap_hist_[static_cast<std::size_t>(k) * H] : hist_dummy,
                           gx, gy, gz, energy))
                continue;
              fxi += gx;
              fyi += gy;
              fzi += gz;
              ep += 0.5 * energy;
            }
          double gap[6];
          wall_gaps(xi, yi, zi, box, gap);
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
            if constexpr (Damping) delta_dot = -sign * (vel[w >> 1] - wall_v[w]);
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
        double* out = &chunk_scalars_[static_cast<std::size_t>(c) * kScalars];
        out[0] = ep;
        out[1] = maxov;
        for (int w = 0; w < 6; ++w) out[2 + w] = wf[w];
      }
      // After the barrier every chunk is done: add each chunk's spill to the next chunk's rows.
#pragma omp for schedule(dynamic, 1)
      for (int c = 1; c < nchunks; ++c) {
        const long b = c * chunk, e = std::min<long>(n, b + span);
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
      const double* in = &chunk_scalars_[static_cast<std::size_t>(c) * kScalars];
      epot_ += in[0];
      max_overlap_ = std::max(max_overlap_, in[1]);
      for (int w = 0; w < 6; ++w) wall_force_[w] += in[2 + w];
    }
  }

  // Every listed pair with overlap > 0 (i < j by slot): visit(i, j, distance, overlap, elastic force).
  template <class Visit>
  void for_each_contact(const ParticleState& s, const NeighbourList& list, const Box& box, Visit&& visit) const {
    const MinimumImage mi(box);
    for_each_entry(list, s.size(), [&](int i, int j, long k, bool wrap) {
      if (wrap && j < i) return;  // a wrap pair is in both rows: once, from the lower slot
      const PairGap g = pair_gap(s, mi, i, j);
      if (!g.touching()) return;
      double h[H > 0 ? H : 1] = {};
      if constexpr (H > 0) std::copy_n(&(wrap ? wrap_hist_ : hist_)[static_cast<std::size_t>(k) * H], H, h);
      const double d = std::sqrt(g.d2);
      visit(i, j, d, g.rs - d, Law::force(params_, g.rs - d, 0.0, h));  // elastic part (static state)
    });
  }

  // Each particle-wall contact: visit(slot, wall index, overlap, elastic force).
  template <class Visit>
  void for_each_wall_contact(const ParticleState& s, const Box& box, Visit&& visit) const {
    for (int i = 0; i < s.size(); ++i) {
      double gap[6];
      wall_gaps(s.x[i], s.y[i], s.z[i], box, gap);
      for (int w = 0; w < 6; ++w) {
        const double delta = s.r[i] - gap[w];
        if (delta <= 0) continue;
        double h[H > 0 ? H : 1] = {};
        if constexpr (H > 0) std::copy_n(&wall_hist_[(static_cast<std::size_t>(i) * 6 + w) * H], H, h);
        visit(i, w, delta, Law::force(params_, delta, 0.0, h));
      }
    }
  }

 private:
  static constexpr std::size_t kScalars = 16;  // 8 used: energy, max overlap, six wall forces

  // Every entry of the half list, then of the wrap list: visit(slot i, slot j, entry k, wrap?).
  // The order is the lists' own, so a visitor's sums are as fixed as the lists.
  template <class Visit>
  static void for_each_entry(const NeighbourList& list, int n, Visit&& visit) {
    for (int i = 0; i < n; ++i)
      for (long k = list.row_begin(i); k < list.row_end(i); ++k) visit(i, list.neighbour(k), k, false);
    for (int i = 0; i < n; ++i)
      for (long k = list.wrap_begin(i); k < list.wrap_end(i); ++k) visit(i, list.wrap_neighbour(k), k, true);
  }

  static std::uint64_t pair_key(long a, long b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
  }

  Params params_;
  std::vector<double> hist_, wrap_hist_, wall_hist_;
  std::unordered_map<std::uint64_t, double> old_hist_;
  std::vector<double> spill_;          // per chunk: reaction forces on the next span slots
  std::vector<double> chunk_scalars_;  // per chunk: energy, max overlap, six wall forces
  double epot_ = 0, max_overlap_ = 0;
  std::array<double, 6> wall_force_{};
};

}  // namespace granforce::dem
