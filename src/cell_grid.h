// Uniform 2D bucket grid over a wall: all contacts within distance R of a point in O(local) time.
// Why: the analyser visits every centre's neighbourhood once (all radii from one pass), and a scan
// of every contact per centre would be O(n²).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "src/resource_guard.h"

namespace granforce {

class CellGrid {
 public:
  CellGrid(const Eigen::Matrix2Xd& points, double lx, double ly, double cell) : pts_(&points) {
    cell_ = std::max(cell, 1e-12);
    const double bins_x = std::ceil(lx / cell_), bins_y = std::ceil(ly / cell_);
    require_memory(bins_x * bins_y * 4, "a wall of " + std::to_string(lx) + " x " + std::to_string(ly) +
                                            " (in r_max): its contact grid");
    nx_ = std::max(1, static_cast<int>(checked_count(bins_x, 2e9, "the wall's contact grid along x")));
    ny_ = std::max(1, static_cast<int>(checked_count(bins_y, 2e9, "the wall's contact grid along y")));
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

  // Calls visit(j, distance) for every point j with |p_j - c| <= radius (in index order per bucket).
  template <class Visit>
  void for_each_within(double cx, double cy, double radius, Visit&& visit) const {
    const int x0 = ix(cx - radius), x1 = ix(cx + radius), y0 = iy(cy - radius), y1 = iy(cy + radius);
    const double r2 = radius * radius;
    for (int by = y0; by <= y1; ++by)
      for (int bx = x0; bx <= x1; ++bx) {
        const int b = index(bx, by);
        for (int k = start_[b]; k < start_[b + 1]; ++k) {
          const int j = items_[k];
          const double dx = (*pts_)(0, j) - cx, dy = (*pts_)(1, j) - cy;
          const double d2 = dx * dx + dy * dy;
          if (d2 <= r2) visit(j, std::sqrt(d2));
        }
      }
  }

 private:
  int ix(double x) const { return std::clamp(static_cast<int>(std::floor(x / cell_)), 0, nx_ - 1); }
  int iy(double y) const { return std::clamp(static_cast<int>(std::floor(y / cell_)), 0, ny_ - 1); }
  int index(int bx, int by) const { return by * nx_ + bx; }

  const Eigen::Matrix2Xd* pts_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<int> start_, items_;
};

}  // namespace granforce
