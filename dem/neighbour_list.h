// The half Verlet list with a skin, independent of the contact law (one class for every law).
//
// Why this shape:
// - A cell list sorts the particles by cell at every rebuild (counting sort), so neighbours in
//   space are neighbours in memory; the engine applies the new order to its state.
// - Half list: each pair once, j > i by slot, for Newton's third law as LAMMPS's `newton on`.
//   Slots are in cell order, so "j > i" is the half stencil: cells before i's own are never scanned.
// - Packed (CSR) rows, so the force loop streams through the list.
// - A periodic box (walls only at z0, z1) orders its cells with z fastest and the longer periodic
//   axis slowest, so that a thin slab still has many chunks (z slowest would leave a 12 r_max slab
//   with about three, and two threads with one of them idle a third of the time). Pairs that touch
//   across the slow axis's period would then be N slots apart; they are kept apart, in a full
//   "wrap" list (each side lists the other and takes only its own force), so reactions never
//   reach further than `span`. A walled box keeps x fastest and z slowest.
// - Chunks of at least `span` rows, a fixed function of the list alone (not of the threads): the
//   force loop adds every reaction force in an order fixed by the list (dem/contact_loop.h).
// - The list stays valid while 2·(max displacement) + 2·(max radius growth) since the build is
//   below the skin. (The exact bound, the two largest of displacement + growth summed, rebuilds
//   10 % less often at N = 8000 but changes the default bytes; dem/NOTES.md, session 4.)
// - A stencil cell is scanned only where i is within r_i + r_max + skin of its face: along each
//   axis i's distance to its own cell's face bounds its distance to every particle beyond it.
//   Where a cell is narrower than 2 (r_i + r_max + skin), as in a dense packing, at most one face
//   per axis is out of reach, so a sphere near a corner of its cell scans as few as 8 of the 27
//   stencil cells (a dilute start's larger cells can skip more). Every skipped
//   pair is one the distance test would refuse, so the list, its order and every byte of a run
//   stay the same (dem/NOTES.md, session 17).
#pragma once

#include <utility>
#include <vector>

#include "dem/big_vector.h"
#include "dem/packing.h"
#include "dem/particle_state.h"

namespace granforce::dem {

class NeighbourList {
 public:
  NeighbourList(int n, double skin, int threads);

  // First half of a rebuild: cells of the current positions and the new slot order (new slot ->
  // old slot). The old rows stay readable until build().
  const std::vector<int>& sort(const ParticleState& s, const Box& box);
  // Second half, on the state permuted by sort()'s order: rows of the pairs closer than
  // r_i + r_j + skin, chunks, and the reference positions for stale().
  void build(const ParticleState& s, const Box& box);
  // True when some pair may have closed the skin since the last build.
  bool stale(const ParticleState& s) const;

  long row_begin(int i) const { return start_[i]; }
  long row_end(int i) const { return start_[i + 1]; }
  int neighbour(long k) const { return nbr_[k]; }
  // The wrap list (periodic boxes only; empty rows otherwise): row i holds every j that touches i
  // only across the slow periodic axis, and j's row holds i.
  long wrap_begin(int i) const { return wrap_start_[i]; }
  long wrap_end(int i) const { return wrap_start_[i + 1]; }
  int wrap_neighbour(long k) const { return wrap_nbr_[k]; }
  const long* wrap_rows() const { return wrap_start_.data(); }
  const int* wrap_neighbours() const { return wrap_nbr_.data(); }
  std::size_t wrap_entries() const { return wrap_nbr_.size(); }
  const long* rows() const { return start_.data(); }  // row i is [rows()[i], rows()[i + 1])
  // Whether row i of the half list may hold a pair through a periodic face (then its distances
  // need the minimum image); 0 for every row of a walled box. Rows without it take the direct
  // difference, which is the minimum image for them until the next build: their pairs were
  // within r_i + r_j + skin without a shift, and move less than a skin before the list is stale.
  const unsigned char* row_shifted() const { return row_shifted_.data(); }
  const int* neighbours() const { return nbr_.data(); }
  bool empty() const { return nbr_.empty() && wrap_nbr_.empty(); }
  std::size_t entries() const { return nbr_.size(); }

  long span() const { return span_; }    // rows reach at most span - 1 slots ahead
  long chunk() const { return chunk_; }  // rows per chunk, >= span
  int chunks() const { return nchunks_; }
  long builds() const { return builds_; }
  double skin() const { return skin_; }

  // Listed pairs (i < j, by original id), for the brute-force comparison in the tests.
  std::vector<std::pair<long, long>> listed_pairs(const BigVector<long>& ids) const;

 private:
  void rows_walled(const ParticleState& s);
  void rows_periodic(const ParticleState& s, const Box& box);

  static constexpr long kMaxChunks = 64;  // independent of the thread count

  // Along axis a, whether particle (coordinate v, cell c, radius ri) can reach the stencil cell
  // below its own (below = 1) and the one above (above = 1): 0 where it is at least
  // ri + r_max + skin (and a rounding slack) from that face.
  struct Reach {
    int below, above;
  };
  Reach reach(double v, int c, int a, double ri) const {
    const double cut = ri + rmax_ + skin_ + trim_slack_[a];
    const double face = cell_lo_[a] + c * cell_size_[a];
    return {v - face < cut ? 1 : 0, face + cell_size_[a] - v < cut ? 1 : 0};
  }

  int n_;
  double skin_;
  int threads_;
  int nc_[3] = {1, 1, 1};
  double cell_size_[3] = {0, 0, 0}, cell_lo_[3] = {0, 0, 0}, trim_slack_[3] = {0, 0, 0};
  double rmax_ = 0;
  BigVector<long> cell_of_, lscratch_;
  std::vector<long> cell_start_, cell_fill_;
  std::vector<int> order_;
  BigVector<int> nbr_, count_, scratch_;  // nbr_: row i is [start_[i], start_[i+1])
  BigVector<long> start_;
  BigVector<int> wrap_nbr_, wrap_count_, wrap_scratch_;  // the wrap list, likewise
  BigVector<long> wrap_start_;
  BigVector<unsigned char> row_shifted_;
  int cap_ = 32, wrap_cap_ = 8;
  int axis_fast_ = 0, axis_mid_ = 1, axis_slow_ = 2;  // cell order: index = (slow · mid + mid) · fast + fast
  long span_ = 1, chunk_ = 1;
  int nchunks_ = 1;
  BigVector<double> x0_, y0_, z0_, r0_;
  long builds_ = 0;
};

}  // namespace granforce::dem
