// Uniform 2D bucket grid over a wall: all contacts within distance R of a point in O(local) time.
// Why: the analyser visits every centre's neighbourhood once (all radii from one pass), and a scan
// of every contact per centre would be O(n²).
// A periodic wall (WallGeometry::periodic) wraps the buckets and measures minimum-image distances,
// so a disk near one edge continues across it; the radius must then stay <= min(lx, ly) / 2, or a
// point would be counted once per image (the callers check that bound).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "src/resource_guard.h"

namespace granforce {

class CellGrid {
 public:
  CellGrid(const Eigen::Matrix2Xd& points, double lx, double ly, double cell, bool periodic = false)
      : pts_(&points), lx_(lx), ly_(ly), periodic_(periodic) {
    cell_ = std::max(cell, 1e-12);
    const double bins_x = std::ceil(lx / cell_), bins_y = std::ceil(ly / cell_);
    require_memory(bins_x * bins_y * 4, "a wall of " + std::to_string(lx) + " x " + std::to_string(ly) +
                                            " (in r_max): its contact grid");
    nx_ = std::max(1, static_cast<int>(checked_count(bins_x, 2e9, "the wall's contact grid along x")));
    ny_ = std::max(1, static_cast<int>(checked_count(bins_y, 2e9, "the wall's contact grid along y")));
    if (periodic_) {  // buckets must tile the period exactly for the wrap-around
      cell_x_ = lx / nx_;
      cell_y_ = ly / ny_;
    } else {
      cell_x_ = cell_y_ = cell_;
    }
    start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
    const auto n = points.cols();
    std::vector<int> bin(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      bin[i] = index(ix(points(0, i)), iy(points(1, i)));
      ++start_[bin[i] + 1];
    }
    for (size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    items_.resize(static_cast<size_t>(n));
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (Eigen::Index i = 0; i < n; ++i) items_[fill[bin[i]]++] = static_cast<int>(i);
  }

  // Calls visit(j, distance) for every point j with |p_j - c| <= radius (in index order per bucket;
  // minimum-image distance on a periodic wall).
  template <class Visit>
  void for_each_within(double cx, double cy, double radius, Visit&& visit) const {
    const double r2 = radius * radius;
    if (!periodic_) {
      const int x0 = ix(cx - radius), x1 = ix(cx + radius), y0 = iy(cy - radius), y1 = iy(cy + radius);
      for (int by = y0; by <= y1; ++by)
        for (int bx = x0; bx <= x1; ++bx) visit_bucket(index(bx, by), cx, cy, r2, visit);
      return;
    }
    // Bucket offsets around the centre's bucket, each wrapped once (at most nx_ × ny_ buckets).
    const int cxb = ix(cx), cyb = iy(cy);
    const int rx = std::min(nx_ / 2, static_cast<int>(std::ceil(radius / cell_x_))),
              ry = std::min(ny_ / 2, static_cast<int>(std::ceil(radius / cell_y_)));
    const int x_hi = (2 * rx + 1 > nx_) ? rx - 1 : rx, y_hi = (2 * ry + 1 > ny_) ? ry - 1 : ry;
    for (int oy = -ry; oy <= y_hi; ++oy)
      for (int ox = -rx; ox <= x_hi; ++ox)
        visit_bucket(index(wrap(cxb + ox, nx_), wrap(cyb + oy, ny_)), cx, cy, r2, visit);
  }

 private:
  template <class Visit>
  void visit_bucket(int b, double cx, double cy, double r2, Visit& visit) const {
    for (int k = start_[b]; k < start_[b + 1]; ++k) {
      const int j = items_[k];
      double dx = (*pts_)(0, j) - cx, dy = (*pts_)(1, j) - cy;
      if (periodic_) {
        dx -= lx_ * std::round(dx / lx_);
        dy -= ly_ * std::round(dy / ly_);
      }
      const double d2 = dx * dx + dy * dy;
      if (d2 <= r2) visit(j, std::sqrt(d2));
    }
  }
  static int wrap(int b, int n) { return ((b % n) + n) % n; }
  int ix(double x) const { return std::clamp(static_cast<int>(std::floor(x / cell_x_)), 0, nx_ - 1); }
  int iy(double y) const { return std::clamp(static_cast<int>(std::floor(y / cell_y_)), 0, ny_ - 1); }
  int index(int bx, int by) const { return by * nx_ + bx; }

  const Eigen::Matrix2Xd* pts_;
  double lx_ = 0, ly_ = 0;
  bool periodic_ = false;
  double cell_ = 1, cell_x_ = 1, cell_y_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<int> start_, items_;
};

}  // namespace granforce
