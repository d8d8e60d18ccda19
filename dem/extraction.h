// Extraction: from the engine's final state to the packing (original particle order) and to the
// six wall force fields the analysers see (Packing -> WallForceField).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "dem/packing.h"
#include "dem/particle_state.h"
#include "dem/static_analysis.h"
#include "src/wall_force_field.h"

namespace granforce::dem {

// The packing of state s in box b (particle order by id), with `like`'s law, density and seed.
Packing to_packing(const ParticleState& s, const Box& b, const Packing& like);

// The six wall fields of an analysed state: wall's own 2D coordinates (x0/x1 -> (y, z), y0/y1 ->
// (x, z), z0/z1 -> (x, y), origin at the box corner), contacts in particle-id order, normal
// elastic force, particle radius; provenance `source`, `seed`, `params` plus wall and wall_axes.
std::array<WallForceField, 6> wall_fields_from(const Analysis& a, const ParticleState& s, const Box& b,
                                               const std::string& source, std::uint64_t seed,
                                               const std::map<std::string, std::string>& params, double r_max);

// Metadata of a packing: its law's row parameters, N, ν, the sampled radius range and the box.
std::map<std::string, std::string> packing_parameters(const Packing& p, double nu);

}  // namespace granforce::dem
