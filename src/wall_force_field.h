// Hub types: the one currency between force sources (DEM, generators) and analysers.
//
// A WallForceField is the set of contacts on one flat wall, in the wall's own 2D coordinates
// (origin at a corner, 0 <= x <= lx, 0 <= y <= ly). Analysers see only this type, never a Packing,
// so a DEM wall and a synthetic wall go through exactly the same code.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>

namespace granforce {

struct WallGeometry {
  double lx = 0;     // wall extent along its first axis
  double ly = 0;     // wall extent along its second axis
  double r_max = 0;  // largest particle radius: the unit of R* = R / r_max
  // Periodic in both in-plane directions with periods lx, ly (a slab's wall, which has no edges):
  // distances are minimum-image, every contact may be a cell centre, R_max <= min(lx, ly) / 2.
  bool periodic = false;

  // The in-plane separation b - a: minimum-image on a periodic wall, plain otherwise.
  Eigen::Vector2d separation(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    Eigen::Vector2d d = b - a;
    if (periodic) {
      d.x() -= lx * std::round(d.x() / lx);
      d.y() -= ly * std::round(d.y() / ly);
    }
    return d;
  }
};

// Where a field came from; written into every output's metadata.
struct Provenance {
  std::string source = "unknown";  // dem, qmodel, fitted, uniform, grf, shuffle, ...
  std::uint64_t seed = 0;
  // Every other parameter (volume_fraction, wall, C, preset, ...), kept sorted by key so that the
  // same parameters always serialise to the same bytes.
  std::map<std::string, std::string> parameters;
};

struct WallForceField {
  WallGeometry wall;
  Eigen::Matrix2Xd positions;  // contact points, 2 x n
  Eigen::VectorXd forces;      // normal contact force on the wall, n
  Eigen::VectorXd radii;       // radius of the particle making each contact, n
  Provenance provenance;

  Eigen::Index size() const { return forces.size(); }
};

// Throws InputError naming `where` if sizes disagree, a value is not finite, a force or radius is
// negative, a point lies outside the wall, or the field is empty.
void validate(const WallForceField& field, const std::string& where);

}  // namespace granforce
