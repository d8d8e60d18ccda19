// The limited-memory inverse Hessian of L-BFGS (dem/lbfgs.h), kept as its last m pairs
// (s_i, y_i) and applied in the compact form of Byrd, Nocedal & Schnabel (Math. Prog. 63, 129
// (1994), eq. 3.1 with H0 = γI):
//
//   H g = γ g + S p − γ Y u,   u = R⁻¹ Sᵀg,   p = R⁻ᵀ ((D + γ YᵀY) u − γ Yᵀg),
//
// with the pairs in age order, R_ij = s_i·y_j (i <= j), D = diag(s_i·y_i) and γ = s·y / y·y of
// the newest pair (Nocedal & Wright eq. 7.20). In exact arithmetic this is the two-loop
// recursion's H g, and tests/test_dem_lbfgs_history.cc checks it against the dense BFGS update.
//
// Why the compact form rather than the two-loop recursion: at N >= 10⁵ the 2m history vectors do
// not fit in any cache, and the recursion streams them 2m times, each pass also reading and
// writing q: 8m = 64 vectors of 3N doubles from memory per iteration at m = 8 (counted from the
// code, not measured). The compact form needs two passes over the history. The first takes the
// new pair, writing s and y, and forms every dot product it needs: Sᵀg, Yᵀg, and the new column
// of R and of YᵀY (s_i·y and y_i·y, computed, not differenced). The second forms H g, and g·(H g)
// beside it. Before it, L-BFGS ran at 1.0·10⁷ particle-steps/s on the 10⁵ slab, against 3·10⁷ for
// MD on the same forces; perf put a quarter of its time in the recursion (dem/NOTES.md, session
// 15).
//
// Why the pairs stay double (float was tried, session 15): float halves the history's traffic
// (to about 22 vectors per iteration, from 39, both counted) and gave 1.45 against 1.28·10⁷
// particle-steps/s on the 10⁵ slab, but took more steps: over seeds 1–8 at N = 8000, 6573
// against 5120 on the cube and 6703 against 6017 on the slab. Our reading, not tested further:
// rounding y element by element adds noise of about 6·10⁻⁸ |y| in every direction, and so buries
// the curvature of the modes softer than that fraction of the stiffest, the soft modes in which
// the creep moves.
//
// Vectors are indexed as the caller's are (3 k + axis for the particle k of dem/lbfgs.h). Every
// dot product is a fixed-order sum (dem/thread_sums.h, in blocks of particles, each block in four
// interleaved lanes), so 1 and 2 threads give the same bytes.
#pragma once

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <limits>
#include <vector>

#include "dem/big_vector.h"
#include "dem/thread_sums.h"

namespace granforce::dem {

// f(o, lane) for o in [o0, o1), lane = (o − o0) mod 4, unrolled by four so that each lane's sum
// is its own register chain (o0 is a multiple of 4: blocks start at multiples of kBlock slots).
template <class F>
inline void for_lanes(std::size_t o0, std::size_t o1, F&& f) {
  std::size_t o = o0;
  for (; o + 4 <= o1; o += 4) f(o, 0), f(o + 1, 1), f(o + 2, 2), f(o + 3, 3);
  for (; o < o1; ++o) f(o, static_cast<int>((o - o0) & 3));
}

// Stores v0, v1 at p and p + 1 past the caches (SSE2's non-temporal store; p 16-byte aligned;
// plain stores without SSE2). Why: a vector written in one pass over the history and first read
// in a later one is evicted before that read anyway at N >= 10⁵ (the history is 430 MB at
// N = 10⁶), and an ordinary store first reads the line it writes, traffic that the non-temporal
// store does not make. The values, and so the bytes, are the same. Measured at N = 10⁶ (2 threads,
// a scratch timing of the two passes): renew 19.1 → 18.4 ms, apply, with the largest |q_i|² that
// was its own pass in dem/lbfgs.h, 8.9 → 8.1 ms. In a whole run this is within the noise: a 10⁶
// slab to step 2500 took 212.5 s with it and 211.8 s without (dem/NOTES.md, session 18).
inline void store_past_cache(double* p, double v0, double v1) {
#if defined(__SSE2__)
  _mm_stream_pd(p, _mm_set_pd(v1, v0));
#else
  p[0] = v0, p[1] = v1;
#endif
}
// Orders the non-temporal stores before what follows (the pass's end).
inline void stores_past_cache_done() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}
inline bool aligned16(const void* p) { return (reinterpret_cast<std::uintptr_t>(p) & 15) == 0; }

// |v_k|² of the particle whose components start at v[o] (o = 3 k).
inline double particle_norm2(const double* v, std::size_t o) {
  return v[o] * v[o] + v[o + 1] * v[o + 1] + v[o + 2] * v[o + 2];
}

template <int M>
class LbfgsHistory {
 public:
  LbfgsHistory(int particles, ThreadSums& sums) : n_(particles), sums_(sums) {
    const std::size_t n3 = 3 * static_cast<std::size_t>(particles);
    for (auto& v : s_) v.assign(n3, 0.0);
    for (auto& v : y_) v.assign(n3, 0.0);
  }
  int stored() const { return stored_; }
  double gamma() const { return gamma_; }
  // Forget every pair (the direction was not downhill, or the line search failed).
  void clear() { stored_ = 0; }

  // The pass over the history at a new gradient g. With `step` (the move just made, s = c · step,
  // and the gradient before it, g_old), the pair (s, y = g − g_old) is formed and kept where its
  // curvature s·y and y·y are positive (the oldest pair makes room); returns whether it was kept.
  // Without `step`, only the dot products with g are renewed. Either way apply() may follow.
  bool renew(const BigVector<double>& g, const BigVector<double>* step, double c, const BigVector<double>* g_old) {
    const int old = stored_;
    std::array<const double*, M> so{}, yo{};
    for (int a = 0; a < old; ++a) so[a] = s_[slot(a)].data(), yo[a] = y_[slot(a)].data();
    const int spare = slot_free();
    double* sn = s_[spare].data();
    double* yn = y_[spare].data();
    const bool pair = step != nullptr;
    const double* dir = pair ? step->data() : nullptr;
    const double* gp = pair ? g_old->data() : nullptr;
    const double* gv = g.data();
    // acc: [4a, 4a+1, 4a+2, 4a+3] = s_a·g, y_a·g, s_a·y, y_a·y for the old pairs a; then the new
    // pair's s·g, y·g, s·y, y·y.
    constexpr int K = 4 * M + 4;
    const auto acc = sums_.template sum_ranges<K>(n_, [&](int i0, int i1, double* out) {
      const std::size_t o0 = 3 * static_cast<std::size_t>(i0), o1 = 3 * static_cast<std::size_t>(i1);
      if (pair) {
        double l[4][4] = {};  // [sum][lane]
        auto lane = [&](std::size_t o, int t, double& s, double& y) {
          s = c * dir[o], y = gv[o] - gp[o];
          l[0][t] += s * gv[o], l[1][t] += y * gv[o], l[2][t] += s * y, l[3][t] += y * y;
        };
        std::size_t o = o0;
        if (aligned16(sn + o0) && aligned16(yn + o0)) {  // for_lanes' lanes, the new pair stored past the caches
          for (; o + 4 <= o1; o += 4) {
            double s[4], y[4];
            for (int t = 0; t < 4; ++t) lane(o + t, t, s[t], y[t]);
            store_past_cache(sn + o, s[0], s[1]), store_past_cache(sn + o + 2, s[2], s[3]);
            store_past_cache(yn + o, y[0], y[1]), store_past_cache(yn + o + 2, y[2], y[3]);
          }
          stores_past_cache_done();
        }
        for (; o < o1; ++o) lane(o, static_cast<int>((o - o0) & 3), sn[o], yn[o]);
        for (int q = 0; q < 4; ++q) out[4 * M + q] = (l[q][0] + l[q][1]) + (l[q][2] + l[q][3]);
      }
      for (int a = 0; a < old; ++a) {
        const double* sa = so[a];
        const double* ya = yo[a];
        double l[4][4] = {};  // [sum][lane]
        if (pair) {
          for_lanes(o0, o1, [&](std::size_t o, int t) {
            const double sv = sa[o], yv = ya[o], yw = yn[o];
            l[0][t] += sv * gv[o], l[1][t] += yv * gv[o], l[2][t] += sv * yw, l[3][t] += yv * yw;
          });
        } else {
          for_lanes(o0, o1, [&](std::size_t o, int t) {
            const double sv = sa[o], yv = ya[o];
            l[0][t] += sv * gv[o], l[1][t] += yv * gv[o];
          });
        }
        for (int q = 0; q < 4; ++q) out[4 * a + q] = (l[q][0] + l[q][1]) + (l[q][2] + l[q][3]);
      }
    });
    for (int a = 0; a < old; ++a) sg_[slot(a)] = acc[4 * a], yg_[slot(a)] = acc[4 * a + 1];
    if (!pair) return false;
    const double sg = acc[4 * M], yg = acc[4 * M + 1], sy = acc[4 * M + 2], yy = acc[4 * M + 3];
    if (!(sy > 0 && yy > 0)) return false;
    for (int a = 0; a < old; ++a) {
      const int j = slot(a);
      sy_[j][spare] = acc[4 * a + 2];
      yy_[j][spare] = yy_[spare][j] = acc[4 * a + 3];
    }
    sy_[spare][spare] = sy;
    yy_[spare][spare] = yy;
    sg_[spare] = sg;
    yg_[spare] = yg;
    gamma_ = sy / yy;
    if (stored_ == M) {  // the oldest pair's slot becomes the spare
      first_ = (first_ + 1) % (M + 1);
      --stored_;
    }
    order_[(first_ + stored_) % (M + 1)] = spare;
    ++stored_;
    return true;
  }

  // q = H g from the pairs and the dot products of the last renew(g) (stored() > 0); returns g·q,
  // or NaN when the small triangular systems break down (the caller then forgets the pairs).
  // With q2max, also the largest |q_i|² over particles (a maximum: exact in any order).
  double apply(const BigVector<double>& g, BigVector<double>& q, double* q2max = nullptr) const {
    const int k = stored_;
    std::array<double, M> u{}, p{};
    // u = R⁻¹ a (back substitution), a_i = s_i·g.
    for (int i = k - 1; i >= 0; --i) {
      double v = sg_[slot(i)];
      for (int j = i + 1; j < k; ++j) v -= sy_[slot(i)][slot(j)] * u[j];
      u[i] = v / sy_[slot(i)][slot(i)];
    }
    // w = (D + γ YᵀY) u − γ b, then p = R⁻ᵀ w (forward substitution).
    for (int i = 0; i < k; ++i) {
      double w = sy_[slot(i)][slot(i)] * u[i] - gamma_ * yg_[slot(i)];
      for (int j = 0; j < k; ++j) w += gamma_ * yy_[slot(i)][slot(j)] * u[j];
      for (int j = 0; j < i; ++j) w -= sy_[slot(j)][slot(i)] * p[j];
      p[i] = w / sy_[slot(i)][slot(i)];
    }
    std::array<const double*, M> so{}, yo{};
    std::array<double, M> cs{}, cy{};
    for (int a = 0; a < k; ++a) {
      so[a] = s_[slot(a)].data(), yo[a] = y_[slot(a)].data();
      cs[a] = p[a], cy[a] = -gamma_ * u[a];
      if (!std::isfinite(cs[a]) || !std::isfinite(cy[a])) return std::numeric_limits<double>::quiet_NaN();
    }
    const double* gv = g.data();
    double* qv = q.data();
    const double gm = gamma_;
    block_max_.assign(static_cast<std::size_t>((n_ + ThreadSums::kBlock - 1) / ThreadSums::kBlock), 0.0);
    const double gq = sums_.template sum_ranges<1>(n_, [&](int i0, int i1, double* out) {
      // The block is formed in a buffer of the caches, then stored past them (store_past_cache).
      alignas(16) double buf[3 * ThreadSums::kBlock];
      const std::size_t o0 = 3 * static_cast<std::size_t>(i0), o1 = 3 * static_cast<std::size_t>(i1);
      const std::size_t len = o1 - o0;
      const double* gb = gv + o0;
      for (std::size_t o = 0; o < len; ++o) buf[o] = gm * gb[o];
      for (int a = 0; a < k; ++a) {
        const double *sa = so[a] + o0, *ya = yo[a] + o0;
        const double ca = cs[a], da = cy[a];
        for (std::size_t o = 0; o < len; ++o) buf[o] += ca * sa[o] + da * ya[o];
      }
      double l[4] = {};
      for_lanes(0, len, [&](std::size_t o, int t) { l[t] += gb[o] * buf[o]; });
      out[0] = (l[0] + l[1]) + (l[2] + l[3]);
      double m = 0;
      for (std::size_t o = 0; o + 3 <= len; o += 3) m = std::max(m, particle_norm2(buf, o));
      block_max_[static_cast<std::size_t>(i0 / ThreadSums::kBlock)] = m;
      std::size_t o = 0;
      if (aligned16(qv + o0)) {
        for (; o + 2 <= len; o += 2) store_past_cache(qv + o0 + o, buf[o], buf[o + 1]);
        stores_past_cache_done();
      }
      for (; o < len; ++o) qv[o0 + o] = buf[o];
    })[0];
    if (q2max && !block_max_.empty()) *q2max = *std::max_element(block_max_.begin(), block_max_.end());
    return gq;
  }

 private:
  int slot(int age) const { return order_[(first_ + age) % (M + 1)]; }  // age 0: the oldest
  int slot_free() const {
    bool used[M + 1] = {};
    for (int a = 0; a < stored_; ++a) used[slot(a)] = true;
    int f = 0;
    while (used[f]) ++f;
    return f;
  }

  int n_;
  ThreadSums& sums_;
  std::array<BigVector<double>, M + 1> s_, y_;  // M + 1 slots: the new pair is formed in the spare
  std::array<int, M + 1> order_{};              // ring of slots, oldest first from first_
  int first_ = 0, stored_ = 0;
  double gamma_ = 0;
  std::array<std::array<double, M + 1>, M + 1> sy_{}, yy_{};  // by slot: s_i·y_j (i older or equal), y_i·y_j
  std::array<double, M + 1> sg_{}, yg_{};                     // by slot: s_i·g, y_i·g at the last renew
  mutable std::vector<double> block_max_;                     // apply's largest |q_i|² by block of ThreadSums
};

}  // namespace granforce::dem
