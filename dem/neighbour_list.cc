#include "dem/neighbour_list.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "src/errors.h"

namespace granforce::dem {

NeighbourList::NeighbourList(int n, double skin, int threads) : n_(n), skin_(skin), threads_(threads) {
  const auto N = static_cast<std::size_t>(n);
  cell_of_.resize(N);
  lscratch_.resize(N);
  order_.resize(N);
  count_.assign(N, 0);
  start_.assign(N + 1, 0);
  wrap_count_.assign(N, 0);
  wrap_start_.assign(N + 1, 0);
  row_shifted_.assign(N, 0);
}

const std::vector<int>& NeighbourList::sort(const ParticleState& s, const Box& box) {
  ++builds_;
  double rmax = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : rmax)
  for (int i = 0; i < n_; ++i) rmax = std::max(rmax, s.r[i]);
  const double cut = 2.0 * rmax + skin_;
  const Eigen::Vector3d L = box.hi - box.lo;
  // Cells of at least the cutoff, at most ~2 per particle (a dilute start needs no huge grid).
  int* nc = nc_;
  const double max_cells = 2.0 * n_ + 1000.0;
  for (double h = cut;; h *= 1.1) {
    for (int a = 0; a < 3; ++a) nc[a] = std::max(1, std::min(1024, static_cast<int>(std::floor(L[a] / h))));
    if (static_cast<double>(nc[0]) * nc[1] * nc[2] <= max_cells) break;
  }
  const double cs[3] = {L[0] / nc[0], L[1] / nc[1], L[2] / nc[2]};
  rmax_ = rmax;
  for (int a = 0; a < 3; ++a) {
    cell_size_[a] = cs[a];
    cell_lo_[a] = box.lo[a];
    // Rounding of a coordinate and of its cell (at most a few ulp of |lo| + L) stays far below it.
    trim_slack_[a] = 1e-9 * (std::abs(box.lo[a]) + L[a]);
  }
  const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
  // Cell order (the header says why): walled x, y, z from fastest to slowest; periodic z, the
  // shorter periodic axis, the longer one (x on a tie).
  if (box.periodic_xy) {
    axis_fast_ = 2;
    axis_slow_ = L[1] > L[0] ? 1 : 0;
    axis_mid_ = 1 - axis_slow_;
  } else {
    axis_fast_ = 0, axis_mid_ = 1, axis_slow_ = 2;
  }
  const int af = axis_fast_, am = axis_mid_, as = axis_slow_;
  cell_start_.assign(ncell + 1, 0);
  auto cell_coord = [&](double v, int a) {
    int c = static_cast<int>(std::floor((v - box.lo[a]) / cs[a]));
    return std::clamp(c, 0, nc[a] - 1);
  };
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int i = 0; i < n_; ++i) {
    const int c[3] = {cell_coord(s.x[i], 0), cell_coord(s.y[i], 1), cell_coord(s.z[i], 2)};
    cell_of_[i] = (static_cast<long>(c[as]) * nc[am] + c[am]) * nc[af] + c[af];
  }
  for (int i = 0; i < n_; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n_; ++i) order_[cell_fill_[cell_of_[i]]++] = i;  // new slot -> old slot
  return order_;
}

void NeighbourList::rows_walled(const ParticleState& s) {
  const int* nc = nc_;
  const double* x = s.x.data();
  const double* y = s.y.data();
  const double* z = s.z.data();
  const double* r = s.r.data();
  // Build the half list; grow the per-particle capacity if a particle overflows. Slots are in
  // cell order, so the three cells (cx-1..cx+1, cy', cz') of one stencil row are one contiguous
  // range of slots: nine ranges per particle instead of 27 cells, and of those only the rows
  // after i's own (and the rest of its own row) hold j > i.
  for (;;) {
    scratch_.resize(static_cast<std::size_t>(n_) * cap_);
    int overflow = 0;
    long span = 1;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : overflow, span)
    for (int i = 0; i < n_; ++i) {
      const long c = cell_of_[i];
      const int cx = static_cast<int>(c % nc[0]), cy = static_cast<int>((c / nc[0]) % nc[1]),
                cz = static_cast<int>(c / (static_cast<long>(nc[0]) * nc[1]));
      const double xi = x[i], yi = y[i], zi = z[i], ri = r[i];
      const Reach rx = reach(xi, cx, 0, ri), ry = reach(yi, cy, 1, ri), rz = reach(zi, cz, 2, ri);
      const int x_lo = std::max(0, cx - rx.below), x_hi = std::min(nc[0] - 1, cx + rx.above);
      int cnt = 0;
      int* nb = &scratch_[static_cast<std::size_t>(i) * cap_];
      const int last = cap_ - 1;
      for (int ez = cz; ez <= std::min(nc[2] - 1, cz + rz.above); ++ez)
        for (int ey = ez == cz ? cy : std::max(0, cy - ry.below); ey <= std::min(nc[1] - 1, cy + ry.above); ++ey) {
          const long row = (static_cast<long>(ez) * nc[1] + ey) * nc[0];
          const long j0 = ez == cz && ey == cy ? i + 1 : cell_start_[row + x_lo];
          const long j1 = cell_start_[row + x_hi + 1];
          for (long j = j0; j < j1; ++j) {
            const double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
            const double rc = ri + r[j] + skin_;
            // Branch-free append: the spare slot is overwritten unless the pair is kept.
            nb[std::min(cnt, last)] = static_cast<int>(j);
            cnt += dx * dx + dy * dy + dz * dz < rc * rc ? 1 : 0;
          }
        }
      count_[i] = cnt;
      overflow = std::max(overflow, cnt);
      for (int q = 0; q < std::min(cnt, last); ++q) span = std::max<long>(span, nb[q] - i + 1);
    }
    span_ = span;
    if (overflow < cap_) break;  // the branch-free append needs one spare slot
    cap_ = overflow + 16;
  }
}

namespace {
// Cell c's coordinates (fast, mid, slow) and the first slot index of each stencil row
// (slow offset ds, mid offset dm, in -1..1, wrapped across the periods), times nf.
struct CellRows {
  long cell = -1;
  int cf = 0, cm = 0, cs = 0;
  long row[3][3] = {};
  double shift[3][3][2] = {};  // the row's image: x and y added to x_i - x_j and y_i - y_j
};
CellRows row_table(long c, int nf, int nm, int ns, int axis_mid, const double period[2]) {
  CellRows t;
  t.cell = c;
  t.cf = static_cast<int>(c % nf);
  t.cm = static_cast<int>((c / nf) % nm);
  t.cs = static_cast<int>(c / (static_cast<long>(nf) * nm));
  for (int ds = -1; ds <= 1; ++ds)
    for (int dm = -1; dm <= 1; ++dm) {
      const int es = (t.cs + ds + ns) % ns, em = (t.cm + dm + nm) % nm;
      t.row[ds + 1][dm + 1] = (static_cast<long>(es) * nm + em) * nf;
      // j across the low face is near the high one: x_i - x_j + P, and - P the other way.
      const int ts = t.cs + ds, tm = t.cm + dm;
      const double shift_s = ts < 0 ? period[1 - axis_mid] : (ts >= ns ? -period[1 - axis_mid] : 0.0);
      const double shift_m = tm < 0 ? period[axis_mid] : (tm >= nm ? -period[axis_mid] : 0.0);
      t.shift[ds + 1][dm + 1][axis_mid] = shift_m;
      t.shift[ds + 1][dm + 1][1 - axis_mid] = shift_s;
    }
  return t;
}
}  // namespace

// Periodic in x and y (Box::periodic_xy), cells ordered z (fast, walled), mid, slow (both
// periodic). The stencil's mid and slow cells wrap; each stencil row is one contiguous range of
// slots along z. Pairs through a cell reached across the slow axis's period go to the wrap list,
// from both sides (no "j > i"); the others are the half list, "j > i" tested per pair (the wrap
// along mid breaks the row order's guarantee). Needs at least 3 cells across each periodic axis,
// so that no cell enters the stencil twice.
//
// Distances are minimum-image, with the image fixed per stencil row: a row reached across a
// period P is shifted by P, the others not at all (row_table). Why not MinimumImage::wrap_near per
// pair, as before session 18: its selects, and the divisions that found each particle's cell
// coordinates and rows (now once per cell), were a fifth of the build. The 10⁶ slab's list took
// 91 ms to build on 2 threads, 81-83 ms with the divisions once per cell, 70-75 ms with the row's
// image too (dem/NOTES.md, session 18). It is the same list: where the row's image and
// wrap_near's differ along an axis (by P >= 3 cells), the row's is within 2 cells, so wrap_near's
// is more than P - 2 >= 1 cell away, and wrap_near's is within P/2, so the row's is at least
// P/2 >= 1.5 cells away. Both are then at least one cell, which is at least the cutoff
// 2 r_max + skin >= r_i + r_j + skin, so both refuse the pair. Where they agree, both compute
// d - P, d + P or d (d + 0 is d, or +0 for d = -0).
void NeighbourList::rows_periodic(const ParticleState& s, const Box& box) {
  const int nf = nc_[axis_fast_], nm = nc_[axis_mid_], ns = nc_[axis_slow_];
  const double* x = s.x.data();
  const double* y = s.y.data();
  const double* z = s.z.data();
  const double* r = s.r.data();
  const double period[2] = {box.hi.x() - box.lo.x(), box.hi.y() - box.lo.y()};
  for (;;) {
    scratch_.resize(static_cast<std::size_t>(n_) * cap_);
    wrap_scratch_.resize(static_cast<std::size_t>(n_) * wrap_cap_);
    int overflow = 0, wrap_overflow = 0;
    long span = 1;
#pragma omp parallel num_threads(threads_) reduction(max : overflow, wrap_overflow, span)
    {
      CellRows cur;  // of the cell of this thread's last particle
#pragma omp for schedule(static)
      for (int i = 0; i < n_; ++i) {
        // A cell's coordinates, rows and images are shared by its particles, which are consecutive
        // slots: computed once per cell.
        const long c = cell_of_[i];
        if (c != cur.cell) cur = row_table(c, nf, nm, ns, axis_mid_, period);
        const int cf = cur.cf, cm = cur.cm, cs = cur.cs;
        const double xi = x[i], yi = y[i], zi = z[i], ri = r[i];
        const double at[3] = {xi, yi, zi};
        const Reach rf = reach(at[axis_fast_], cf, axis_fast_, ri), rm = reach(at[axis_mid_], cm, axis_mid_, ri),
                    rs = reach(at[axis_slow_], cs, axis_slow_, ri);
        const int f_lo = std::max(0, cf - rf.below), f_hi = std::min(nf - 1, cf + rf.above);
        int cnt = 0, wcnt = 0;
        bool shifted = false;
        int* nb = &scratch_[static_cast<std::size_t>(i) * cap_];
        int* wb = &wrap_scratch_[static_cast<std::size_t>(i) * wrap_cap_];
        const int last = cap_ - 1, wlast = wrap_cap_ - 1;
        for (int ds = -rs.below; ds <= rs.above; ++ds) {
          const bool across = cs + ds < 0 || cs + ds >= ns;
          for (int dm = -rm.below; dm <= rm.above; ++dm) {
            const long row = cur.row[ds + 1][dm + 1];
            const long j0 = cell_start_[row + f_lo], j1 = cell_start_[row + f_hi + 1];
            const double sx = cur.shift[ds + 1][dm + 1][0], sy = cur.shift[ds + 1][dm + 1][1];
            // Branch-free append (rows_walled): the spare slot is overwritten unless the pair is kept.
            auto scan = [&](long from, int* buf, int& n, int spare) {
              for (long j = from; j < j1; ++j) {
                const double dx = (xi - x[j]) + sx, dy = (yi - y[j]) + sy;
                const double dz = zi - z[j];
                const double rc = ri + r[j] + skin_;
                buf[std::min(n, spare)] = static_cast<int>(j);
                n += dx * dx + dy * dy + dz * dz < rc * rc ? 1 : 0;
              }
            };
            if (across) {
              scan(j0, wb, wcnt, wlast);
            } else {
              shifted = shifted || sx != 0.0 || sy != 0.0;
              scan(std::max<long>(i + 1, j0), nb, cnt, last);
            }
          }
        }
        count_[i] = cnt;
        wrap_count_[i] = wcnt;
        row_shifted_[i] = shifted ? 1 : 0;
        overflow = std::max(overflow, cnt);
        wrap_overflow = std::max(wrap_overflow, wcnt);
        for (int q = 0; q < std::min(cnt, last); ++q) span = std::max<long>(span, nb[q] - i + 1);
      }
    }
    span_ = span;
    if (overflow < cap_ && wrap_overflow < wrap_cap_) break;
    if (overflow >= cap_) cap_ = overflow + 16;
    if (wrap_overflow >= wrap_cap_) wrap_cap_ = wrap_overflow + 16;
  }
}

void NeighbourList::build(const ParticleState& s, const Box& box) {
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int q = 0; q < n_; ++q) lscratch_[q] = cell_of_[order_[q]];
  cell_of_.swap(lscratch_);
  if (box.periodic_xy) {
    if (nc_[0] < 3 || nc_[1] < 3)
      throw InputError("--box: a periodic length must hold at least 3 neighbour cells of 2 r_max + skin (" +
                       std::to_string(nc_[0]) + " x " + std::to_string(nc_[1]) + " here)");
    rows_periodic(s, box);
  } else {
    rows_walled(s);
    std::fill(wrap_count_.begin(), wrap_count_.end(), 0);
    std::fill(row_shifted_.begin(), row_shifted_.end(), 0);
  }
  start_[0] = 0;
  for (int i = 0; i < n_; ++i) start_[i + 1] = start_[i] + count_[i];
  nbr_.resize(static_cast<std::size_t>(start_[n_]));
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int i = 0; i < n_; ++i)
    std::copy_n(scratch_.data() + static_cast<std::size_t>(i) * cap_, count_[i], nbr_.data() + start_[i]);
  wrap_start_[0] = 0;
  for (int i = 0; i < n_; ++i) wrap_start_[i + 1] = wrap_start_[i] + wrap_count_[i];
  wrap_nbr_.resize(static_cast<std::size_t>(wrap_start_[n_]));
  if (!wrap_nbr_.empty())
    for (int i = 0; i < n_; ++i)
      std::copy_n(wrap_scratch_.data() + static_cast<std::size_t>(i) * wrap_cap_, wrap_count_[i],
                  wrap_nbr_.data() + wrap_start_[i]);
  // Chunks for the force loop: at least `span` rows each, about kMaxChunks at most, and a fixed
  // function of the list alone.
  // span_ (the largest j - i + 1 of the half list, at least 1) was found by the rows' scan.
  chunk_ = std::max<long>(span_, (n_ + kMaxChunks - 1) / kMaxChunks);
  nchunks_ = static_cast<int>((n_ + chunk_ - 1) / chunk_);
  // The reference positions for stale(), copied on every thread (a copy: the same bytes).
  for (auto* v : {&x0_, &y0_, &z0_, &r0_}) v->resize(static_cast<std::size_t>(n_));
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int i = 0; i < n_; ++i) x0_[i] = s.x[i], y0_[i] = s.y[i], z0_[i] = s.z[i], r0_[i] = s.r[i];
}

bool NeighbourList::stale(const ParticleState& s) const {
  double maxd2 = 0, maxdr = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : maxd2, maxdr)
  for (int i = 0; i < n_; ++i) {
    const double dx = s.x[i] - x0_[i], dy = s.y[i] - y0_[i], dz = s.z[i] - z0_[i];
    maxd2 = std::max(maxd2, dx * dx + dy * dy + dz * dz);
    maxdr = std::max(maxdr, s.r[i] - r0_[i]);
  }
  return !(2.0 * std::sqrt(maxd2) + 2.0 * maxdr < skin_);
}

std::vector<std::pair<long, long>> NeighbourList::listed_pairs(const BigVector<long>& ids) const {
  std::vector<std::pair<long, long>> out;
  for (int i = 0; i < n_; ++i)
    for (long k = start_[i]; k < start_[i + 1]; ++k) {
      const long a = ids[i], b = ids[nbr_[k]];
      out.emplace_back(std::min(a, b), std::max(a, b));
    }
  for (int i = 0; i < n_; ++i)  // each wrap pair is in both rows: once, from its lower slot
    for (long k = wrap_start_[i]; k < wrap_start_[i + 1]; ++k)
      if (wrap_nbr_[k] > i) {
        const long a = ids[i], b = ids[wrap_nbr_[k]];
        out.emplace_back(std::min(a, b), std::max(a, b));
      }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace granforce::dem
