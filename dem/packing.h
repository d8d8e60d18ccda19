// The DEM's result types (ARCHITECTURE.md "Hub types": Packing is dem/ only; analysers see only the
// WallForceFields made from it).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "src/wall_force_field.h"

namespace granforce::dem {

// Which law and its parameters. One flat struct, so a packing records every law's knobs the same
// way (only those of `law` are used).
struct LawSpec {
  std::string law = "lsd";   // lsd | hertz | hysteretic
  double k = 1e5;            // lsd/hertz stiffness; hysteretic loading stiffness k1
  double k2 = 2e5;           // hysteretic unloading stiffness
  double gamma = -1;         // damping coefficient; < 0: from `restitution` for the smallest pair
  double restitution = 0.5;  // used when gamma < 0 (lsd, hertz: viscous; hysteretic: extra viscous)
  double delta_ref = 0;      // hertz reference overlap for the timestep; 0: 1 % of r_min
};

// Axis-aligned box; its six faces are the walls x0 (x = lo.x), x1 (x = hi.x), y0, y1, z0, z1.
// periodic_xy: periodic along x and y with walls only at z0 and z1 (a wall without edges).
struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Ones();
  bool periodic_xy = false;
  double volume() const { return (hi - lo).prod(); }
  Eigen::Vector3d lengths() const { return hi - lo; }
};

// Minimum-image convention along the periodic axes of a box (x and y when periodic_xy):
// d − L·round(d/L). Why the fast path: without SSE4.1, std::round is a libm call, which was 12 % of a
// slab's DEM run (perf); within half a period (every pair the engine lists, since positions are
// wrapped at each rebuild) round(d/L) is 0, and up to 1.5 periods it is ±1, so d and d ∓ L are the
// same numbers the formula gives (only at |d| = L/2 exactly, no contact, may the sign differ).
struct MinimumImage {
  bool periodic;
  double lx, ly;
  explicit MinimumImage(const Box& b) : periodic(b.periodic_xy), lx(b.hi.x() - b.lo.x()), ly(b.hi.y() - b.lo.y()) {}
  static double wrap1(double d, double l) {
    const double half = 0.5 * l;
    if (d < half && d > -half) return d;
    if (d < 1.5 * l && d > -1.5 * l) return d > 0 ? d - l : d + l;
    return d - l * std::round(d / l);
  }
  void wrap(double& dx, double& dy) const {
    dx = wrap1(dx, lx);
    dy = wrap1(dy, ly);
  }
  // The same for |d| < 1.5 L, as selects the compiler makes branch-free: the engine's case (its
  // centres are wrapped into the box at every rebuild and move less than a skin between them).
  void wrap_near(double& dx, double& dy) const {
    dx = dx > 0.5 * lx ? dx - lx : (dx < -0.5 * lx ? dx + lx : dx);
    dy = dy > 0.5 * ly ? dy - ly : (dy < -0.5 * ly ? dy + ly : dy);
  }
};

struct Packing {
  Eigen::Matrix3Xd positions;   // 3 x N centres
  Eigen::Matrix3Xd velocities;  // 3 x N
  Eigen::VectorXd radii;        // N
  Box box;
  LawSpec law;  // with gamma resolved
  double density = 1.0;
  std::uint64_t seed = 0;

  Eigen::Index size() const { return radii.size(); }
  double volume_fraction() const;
};

// One particle-particle contact of the bulk: i < j (0-based ids), contact point halfway along
// the overlap, unit normal from j to i, normal force on i along the normal.
struct BulkContact {
  long i = 0, j = 0;
  Eigen::Vector3d point;
  Eigen::Vector3d normal;
  double force = 0;
  double overlap = 0;
};

// Wall names in output order; index w: axis w/2, side w%2 (0 = lo, 1 = hi).
inline const std::array<const char*, 6> kWallNames = {"x0", "x1", "y0", "y1", "z0", "z1"};

}  // namespace granforce::dem
