// A scene handed to another engine: what `granforce export lammps` writes as DIR/scene.json and
// `granforce import lammps --scene` reads back, so the import takes walls, law and stiffness from
// the run that made the dump instead of from options typed twice. Its one owner is this file.
//
// scene.json: {"format": "granforce-scene", "version": 1, "particles", "seed", "volume_fraction",
// "radius_ratio", "r_max", "density", "law": {"law", "k", "gamma", "restitution"}, "protocol",
// "growth_steps", "lattice_fraction", "wall_speed", "dt", "epsilon", "max_steps",
// "walls": [xlo, xhi, ylo, yhi, zlo, zhi] (the final walls), "wall_columns": {"x0": "f_wx0", ...}
// (the dump columns of LAMMPS's own wall forces), "files": {"deck", "data", "dump"}}.
#pragma once

#include <array>
#include <string>

#include "dem/make_packing.h"
#include "dem/packing.h"

namespace granforce::dem {

struct Scene {
  DemOptions options;   // as given (law with gamma resolved below)
  LawSpec law;          // resolved: gamma from the restitution coefficient
  Box walls;            // final wall positions
  double dt = 0;
  long growth_steps = 0;
  double wall_speed = 0;  // pressure protocol (resolved)
  std::array<std::string, 6> wall_columns;  // dump column prefix of each wall's own forces
  std::string deck = "in.granforce", data = "initial.data", dump = "final.dump";
};

// The scene of `granforce dem` with these options (validated; InputError names the option).
Scene scene_from_options(const DemOptions& options);

void write_scene_json(const std::string& path, const Scene& scene);
// Throws InputError naming the file and the key on a missing or malformed entry.
Scene read_scene_json(const std::string& path);

}  // namespace granforce::dem
