#include "dem/lammps_deck.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "src/errors.h"
#include "src/text.h"

namespace granforce::dem {
std::string lammps_deck(const Scene& s) {
  const DemOptions& o = s.options;
  if (s.law.law != "lsd")
    throw InputError("--law: '" + s.law.law + "' has no exact LAMMPS counterpart (" +
                     (s.law.law == "hertz" ? std::string("LAMMPS's hertz scales the force by sqrt(R*), granforce's Hertz does not")
                                           : std::string("LAMMPS has no Walton-Braun hysteretic law")) +
                     "); export the scene with --law lsd");
  const std::string K = round_trip(s.law.k), G = round_trip(s.law.gamma);
  const std::string law = "granular hooke " + K + " " + G + " tangential linear_nohistory 0 0 damping velocity";
  const double skin = o.skin > 0 ? o.skin : 0.3 * o.r_max / o.radius_ratio;
  std::ostringstream d;
  d << "# LAMMPS deck written by granforce export lammps: the scene of `granforce dem` with\n"
    << "# N = " << o.particles << ", seed = " << o.seed << ", volume fraction " << round_trip(o.volume_fraction)
    << ", radii uniform in [r_max/" << round_trip(o.radius_ratio) << ", " << round_trip(o.r_max) << "],\n"
    << "# LSD law k = " << K << ", gamma = " << G << ", protocol " << o.protocol
    << ", damped MD until Ekin/Epot <= " << round_trip(o.epsilon) << ".\n"
    << "# Run in this directory: mpirun -np K lmp -in " << s.deck << "  (writes " << s.dump << ")\n"
    << "units lj\natom_style sphere 1\ndimension 3\nboundary f f f\nnewton off\ncomm_modify vel yes\n"
    << "read_data " << s.data << "\n"
    << "pair_style granular\npair_coeff * * " << law.substr(9) << "\n"
    << "neighbor " << round_trip(skin) << " bin\nneigh_modify delay 0 every 1 check yes\n"
    << "timestep " << round_trip(s.dt) << "\n";
  const Box& w = s.walls;
  if (o.protocol == "growth") {
    d << "# Walls: the six faces of the box, fixed.\n";
    for (int k = 0; k < 6; ++k) {
      const int ax = k / 2;
      const std::string pos = round_trip((k & 1) ? w.hi[ax] : w.lo[ax]);
      d << "fix w" << kWallNames[k] << " all wall/gran " << law << ' ' << "xyz"[ax] << "plane "
        << ((k & 1) ? "NULL " + pos : pos + " NULL") << " contacts\n";
    }
  } else {
    // Pressure protocol (walls to the box of ν at constant speed), as granforce moves them.
    const Packing start = initial_packing(o);
    const double dist = 0.5 * ((start.box.hi - start.box.lo).x() - (w.hi - w.lo).x());
    d << "# Walls: planes moving inward at " << round_trip(s.wall_speed) << " until the box of the volume fraction.\n"
      << "variable t equal step*dt\n"
      << "variable d equal \"(v_t*" << round_trip(s.wall_speed) << "<" << round_trip(dist) << ")*v_t*" << round_trip(s.wall_speed) << "+(v_t*"
      << round_trip(s.wall_speed) << ">=" << round_trip(dist) << ")*" << round_trip(dist) << "\"\n"
      << "variable md equal \"-v_d\"\n";
    for (int k = 0; k < 6; ++k) {
      const int ax = k / 2;
      const double pos = (k & 1) ? start.box.hi[ax] : start.box.lo[ax];
      std::string p[3] = {"0", "0", "0"}, n[3] = {"0", "0", "0"}, mv[3] = {"NULL", "NULL", "NULL"};
      p[ax] = round_trip(pos);
      n[ax] = (k & 1) ? "-1" : "1";
      mv[ax] = (k & 1) ? "v_md" : "v_d";
      d << "region r" << kWallNames[k] << " plane " << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << n[0] << ' ' << n[1] << ' '
        << n[2] << " side in move " << mv[0] << ' ' << mv[1] << ' ' << mv[2] << " units box\n";
      d << "fix w" << kWallNames[k] << " all wall/gran/region " << law << " region r" << kWallNames[k] << " contacts\n";
    }
  }
  d << "fix integrate all nve/sphere\n"
    << "# Static criterion: LAMMPS's granular styles tally no energy, so Epot = sum f^2/(2k) over the\n"
    << "# pair contacts and the six walls' contacts (the normal force of each wall is column 2, 3 or 4).\n"
    << "compute ke all ke\ncompute pairf all pair/local force\ncompute pairsq all reduce sumsq c_pairf\n";
  for (int k = 0; k < 6; ++k)
    d << "compute sq" << kWallNames[k] << " all reduce sumsq f_w" << kWallNames[k] << '[' << 2 + k / 2 << "]\n";
  d << "variable epot equal \"(c_pairsq+c_sqx0+c_sqx1+c_sqy0+c_sqy1+c_sqz0+c_sqz1)/(2*" << K << ")\"\n"
    << "variable ratio equal \"c_ke/(v_epot+1e-300)\"\n"
    << "thermo_style custom step c_ke v_epot v_ratio\nthermo_modify norm no format float %.10g\nthermo 1000\n";
  long compression = 0;
  if (o.protocol == "growth") {
    const double s0 = std::cbrt(o.lattice_fraction / o.volume_fraction);
    compression = s.growth_steps;
    d << "# Growth: radii from " << round_trip(s0) << " of full size to full size over " << s.growth_steps << " steps.\n"
      << "variable s equal \"" << round_trip(s0) << "+" << round_trip(1.0 - s0) << "*elapsed/" << s.growth_steps << "\"\n"
      << "fix grow all adapt 1 atom diameter v_s scale yes reset no mass no\n"
      << "run " << s.growth_steps << "\nunfix grow\n";
  } else {
    const Packing start = initial_packing(o);
    const double dist = 0.5 * ((start.box.hi - start.box.lo).x() - (w.hi - w.lo).x());
    compression = static_cast<long>(std::ceil(dist / (s.wall_speed * s.dt))) + 1;
    d << "run " << compression << "\n";
  }
  const long left = std::max(1L, o.max_steps - compression);
  d << "# Relaxation: damped MD until Ekin/Epot <= epsilon, checked every 100 steps.\n"
    << "fix halt all halt 100 v_ratio <= " << round_trip(o.epsilon) << " error continue\n"
    << "run " << left << "\nunfix halt\n"
    << "if \"${ratio} > " << round_trip(o.epsilon) << "\" then \"print 'granforce: NOT static after " << o.max_steps
    << " steps: Ekin/Epot = ${ratio}'\" \"quit 1\"\n"
    << "print 'granforce: static, Ekin/Epot = ${ratio}, Epot = ${epot}'\n"
    << "# The static packing with LAMMPS's own wall forces (f_wX[1] contact flag, [2..4] force on the particle),\n"
    << "# and each wall's load (the normal force on it) as LAMMPS sums it.\n";
  for (int k = 0; k < 6; ++k)
    d << "compute load" << kWallNames[k] << " all reduce sum f_w" << kWallNames[k] << '[' << 2 + k / 2 << "]\n";
  for (int k = 0; k < 6; ++k)
    d << "variable load" << kWallNames[k] << " equal " << ((k & 1) ? "-" : "") << "c_load" << kWallNames[k] << "\n";
  d << "thermo_style custom step c_ke v_epot v_ratio v_loadx0 v_loadx1 v_loady0 v_loady1 v_loadz0 v_loadz1\n"
    << "thermo_modify norm no format float %.17g\n"
    << "dump final all custom 1 " << s.dump << " id type radius x y z";
  // Columns 1-4 of each wall's contact array are what the import reads (flag, force), 24 of a
  // row's 30 values: at N = 10^7 the dump is about 30 · 24 bytes per particle.
  for (int k = 0; k < 6; ++k)
    for (int c = 1; c <= 4; ++c) d << " f_w" << kWallNames[k] << '[' << c << ']';
  d << "\ndump_modify final format float %.17g\nrun 0\nundump final\n"
    << "print 'granforce: wall loads x0 ${loadx0} x1 ${loadx1} y0 ${loady0} y1 ${loady1} z0 ${loadz0} z1 ${loadz1}'\n";
  return d.str();
}

}  // namespace granforce::dem
