// The LAMMPS input deck for a granforce scene (`granforce export lammps`): the same radii and
// start (initial.data, from dem::initial_packing), the same law, walls and protocol, relaxed by
// damped MD (LAMMPS's FIRE ignores granular walls) until Ekin/Epot <= ε, then final.dump with
// LAMMPS's own per-wall contact forces.
//
// What maps to what (LSD, f = k δ + γ δ̇, the one law LAMMPS has in exactly granforce's form):
//   pair            pair_style granular, hooke k γ, damping velocity, tangential linear_nohistory 0 0
//   walls           one `fix wall/gran` (growth: static planes) or `fix wall/gran/region` (pressure:
//                   planes moving inward at granforce's wall speed until the box of ν) per wall, the
//                   same law, with `contacts`, so final.dump carries f_wX[1..4] of each wall
//   growth          fix adapt atom diameter: radii scale from (lattice_fraction/ν)^(1/3) to 1
//                   linearly over growth_steps, masses kept (granforce's growth keeps them too)
//   static          every 100 steps Ekin/Epot <= ε; LAMMPS's granular styles tally no energy, so
//                   Epot = Σ f²/(2k) over pair (compute pair/local force) and wall contacts, exact
//                   for the elastic force and within the dashpot's share, which vanishes as the
//                   packing comes to rest
//   not static      after max_steps the deck prints the ratio and quits with status 1, and writes
//                   no final.dump
// Hertz (LAMMPS's hertz carries a √R* that granforce's does not) and hysteretic (no LAMMPS
// counterpart) are refused by lammps_deck with the reason.
#pragma once

#include <string>

#include "dem/scene.h"

namespace granforce::dem {

// Throws InputError (naming --law) when the scene's law has no exact LAMMPS counterpart.
std::string lammps_deck(const Scene& scene);

}  // namespace granforce::dem
