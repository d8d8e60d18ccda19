#!/usr/bin/env bash
# End to end (issue 15): a frictional Hertz packing made by LAMMPS, imported with LAMMPS's own
# wall forces. Each wall's load in the import must match LAMMPS's own sum over its wall fix to
# 1e-6 relative.
#   granforce dem (N = 2000, frictionless, static) -> LAMMPS data file -> LAMMPS: pair granular
#   hertz + linear_history friction (mu = 0.5), six `fix wall/gran ... contacts` planes with the
#   same law, damped MD -> final.dump with f_wX[*] at %.17g and LAMMPS's per-wall sums
#   (compute reduce sum of each fix's normal column) -> granforce import lammps --wall-columns.
# Usage: lammps_wall_forces.sh GRANFORCE WORK_DIR [N] [RANKS]
set -euo pipefail
GF=$1
WORK=$2
N=${3:-2000}
RANKS=${4:-2}
HERE=$(cd "$(dirname "$0")" && pwd)
. "$HERE/common.sh"
need_engine lmp lammps
rm -rf "$WORK" && mkdir -p "$WORK"
"$GF" dem --particles "$N" --relax fire --threads 2 --seed 3 --quiet --out "$WORK/gf"
python3 "$HERE/dump_to_data.py" "$WORK/gf/packing.dump" "$WORK/start.data"
# Hertz stiffness that gives granforce's mean contact force at its mean overlap (LAMMPS's hertz:
# f = k sqrt(R* delta) delta, R* ~ 0.37 for radii in [0.5, 1]), so the start is near balance.
read -r DT GAMMA KH <<<"$(python3 -c "
import json, sys
s = json.load(open(sys.argv[1])); r = s['results']
delta = r['mean_contact_force'] / s['resolved_law']['k']
print(r['dt'], s['resolved_law']['gamma'], s['resolved_law']['k'] / (0.37 * delta) ** 0.5)" "$WORK/gf/summary.json")"
read -r XLO XHI YLO YHI ZLO ZHI <<<"$(awk 'NR>=6 && NR<=8 {printf "%s %s ", $1, $2}' "$WORK/gf/packing.dump")"
LAW="granular hertz $KH $GAMMA tangential linear_history 2.857e4 0.5 0.5 damping velocity"
cat >"$WORK/in.hertz" <<EOF2
units lj
atom_style sphere
boundary f f f
newton off
comm_modify vel yes
read_data start.data
pair_style granular
pair_coeff * * ${LAW#granular }
neighbor 0.15 bin
neigh_modify delay 0 every 1 check yes
timestep $DT
fix wx0 all wall/gran $LAW xplane $XLO NULL contacts
fix wx1 all wall/gran $LAW xplane NULL $XHI contacts
fix wy0 all wall/gran $LAW yplane $YLO NULL contacts
fix wy1 all wall/gran $LAW yplane NULL $YHI contacts
fix wz0 all wall/gran $LAW zplane $ZLO NULL contacts
fix wz1 all wall/gran $LAW zplane NULL $ZHI contacts
fix integrate all nve/sphere
# Background damping, so the frictional packing comes to rest within the run.
fix calm all viscous 2.0
thermo 1000
run 2000
compute lx0 all reduce sum f_wx0[2]
compute lx1 all reduce sum f_wx1[2]
compute ly0 all reduce sum f_wy0[3]
compute ly1 all reduce sum f_wy1[3]
compute lz0 all reduce sum f_wz0[4]
compute lz1 all reduce sum f_wz1[4]
# Friction at the walls: the largest tangential force component on the z0 wall.
compute tz0 all reduce max f_wz0[2]
compute ke all ke
thermo_style custom step c_ke c_lx0 c_lx1 c_ly0 c_ly1 c_lz0 c_lz1 c_tz0
thermo_modify norm no format float %.17g
dump final all custom 1 final.dump id radius x y z f_wx0[*] f_wx1[*] f_wy0[*] f_wy1[*] f_wz0[*] f_wz1[*]
dump_modify final format float %.17g
run 0
EOF2
( cd "$WORK" && mpirun -np "$RANKS" lmp -in in.hertz -log log.hertz >/dev/null )
"$GF" import lammps "$WORK/final.dump" --walls "$XLO,$XHI,$YLO,$YHI,$ZLO,$ZHI" \
  --wall-columns x0=f_wx0,x1=f_wx1,y0=f_wy0,y1=f_wy1,z0=f_wz0,z1=f_wz1 --out "$WORK/imported"
python3 "$HERE/compare_wall_loads.py" "$WORK/log.hertz" "$WORK/imported/summary.json" lammps-thermo
