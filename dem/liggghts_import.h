// LIGGGHTS's own wall forces. LIGGGHTS writes particles as LAMMPS does (an atom dump, read by
// dem/lammps_import.h), but its wall-contact output differs: per-particle wall forces of primitive
// walls are one summed vector, and per-contact data exist only for mesh walls, through
//   fix wx0 all mesh/surface/stress file wx0.stl type 1        (one mesh per wall)
//   fix walls all wall/gran model hertz tangential history mesh n_meshes 6 meshes wx0 wx1 ...
//   compute wc all wall/gran/local id force
//   dump wd all local N walls.dump c_wc[1] c_wc[2] c_wc[3] c_wc[4] c_wc[5] c_wc[6]
// whose ENTRIES rows are: mesh index (its place in `meshes`, from 0), triangle index, particle id,
// then the contact force on the particle (fx, fy, fz). Other keywords of the compute add columns
// in the compute's documented order (pos 6, vel 6, id 3, force 3, force_normal 3,
// force_tangential 3, torque 3, contactArea 1, heatFlux 1, contactPoint 3); `layout` names the
// keywords the run used. The engine's own total per wall is the mesh/surface/stress fix's global
// vector f_wx0[1..3] (force on the mesh). The compute evaluates the contacts again at dump time,
// after the step's second velocity half-kick, and a run's setup counts the mesh forces twice; the
// dumps agree with the mesh forces on a step taken at rest (velocities zeroed, particle forces held
// at zero: tests/engines/liggghts_wall_forces.sh).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dem/engine_wall_forces.h"
#include "dem/packing.h"

namespace granforce::dem {

// mesh[w] = the mesh index of wall w in the wall/gran fix, or -1 (no engine forces for it).
struct LiggghtsWallMeshes {
  std::array<int, 6> mesh = {-1, -1, -1, -1, -1, -1};
};

// Parses "x0=0,x1=1,..." (each wall and each mesh index at most once).
LiggghtsWallMeshes parse_wall_meshes(const std::string& text, const std::string& option);

// The columns `compute ... wall/gran/local KEYWORDS` writes: where the ids and the force lie.
struct WallLocalLayout {
  int columns = 0;
  int id = -1;     // mesh, triangle, particle
  int force = -1;  // fx, fy, fz
};
// Parses the keyword list ("id force", "pos id force", ...; spaces or commas). It must contain id
// and force; history and delta (of unstated width or place) are refused.
WallLocalLayout parse_wall_local_layout(const std::string& text, const std::string& option);

// Reads the local dump's last snapshot and gives each mapped wall its contacts: a particle's
// entries on one wall (one per triangle touched) are summed into one contact at the particle's
// centre. The packing (from the atom dump, ordered by id) supplies centres and radii. A mesh index
// that no wall maps, or a particle id that the atom dump lacks, is an error naming the row.
EngineWallContacts liggghts_wall_contacts(const std::string& local_dump, const WallLocalLayout& layout,
                                          const LiggghtsWallMeshes& meshes, const Packing& packing,
                                          const std::vector<long>& atom_ids);

}  // namespace granforce::dem
