#!/usr/bin/env bash
# End to end (issue 15): a frictional Hertz packing made by LIGGGHTS, imported with LIGGGHTS's own
# wall forces. Each wall's load in the import must match LIGGGHTS's own total force on that wall's
# mesh (fix mesh/surface/stress, global vector) to 1e-6 relative.
#   granforce dem (N = 2000, frictionless, static) -> data file -> LIGGGHTS: pair gran hertz +
#   tangential history (friction 0.5), one mesh/surface/stress plane per wall in one wall/gran
#   mesh fix, damped MD -> atom dump + local dump of compute wall/gran/local id force at %.17g,
#   on the step LIGGGHTS prints its mesh forces -> granforce import liggghts --wall-contacts.
# Usage: liggghts_wall_forces.sh GRANFORCE WORK_DIR [N]
set -euo pipefail
GF=$1
WORK=$2
N=${3:-2000}
HERE=$(cd "$(dirname "$0")" && pwd)
. "$HERE/common.sh"
need_engine liggghts liggghts
rm -rf "$WORK" && mkdir -p "$WORK"
"$GF" dem --particles "$N" --relax fire --threads 2 --seed 4 --quiet --out "$WORK/gf"
python3 "$HERE/dump_to_data.py" "$WORK/gf/packing.dump" "$WORK/start.data" 1.0
# Hertz: LIGGGHTS's f = (4/3) Y* sqrt(R* delta) delta with Y* = E / (2 (1 - nu^2)); E is chosen so
# that granforce's mean contact force sits at its mean overlap (R* ~ 0.37), near balance.
read -r DT E <<<"$(python3 -c "
import json, sys
s = json.load(open(sys.argv[1])); r = s['results']
delta = r['mean_contact_force'] / s['resolved_law']['k']
kh = s['resolved_law']['k'] / (0.37 * delta) ** 0.5
print(r['dt'], 0.75 * kh * 2 * (1 - 0.3 ** 2))" "$WORK/gf/summary.json")"
read -r XLO XHI YLO YHI ZLO ZHI <<<"$(awk 'NR>=6 && NR<=8 {printf "%s %s ", $1, $2}' "$WORK/gf/packing.dump")"
python3 "$HERE/wall_meshes.py" "$WORK" "$XLO" "$XHI" "$YLO" "$YHI" "$ZLO" "$ZHI"
cat >"$WORK/in.hertz" <<EOF2
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
soft_particles yes
read_data start.data
neighbor 0.15 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype $E
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep $DT
fix wx0 all mesh/surface/stress file wx0.stl type 1
fix wx1 all mesh/surface/stress file wx1.stl type 1
fix wy0 all mesh/surface/stress file wy0.stl type 1
fix wy1 all mesh/surface/stress file wy1.stl type 1
fix wz0 all mesh/surface/stress file wz0.stl type 1
fix wz1 all mesh/surface/stress file wz1.stl type 1
fix walls all wall/gran model hertz tangential history mesh n_meshes 6 meshes wx0 wx1 wy0 wy1 wz0 wz1
fix integrate all nve/sphere
# LIGGGHTS wants the compute before the first run.
compute wc all wall/gran/local id force
thermo 1000
run 2000
# The wall forces of the packing at rest: LIGGGHTS's compute wall/gran/local re-evaluates the
# contacts at the end of a step, after the velocities moved on by half a step, and its mesh forces
# are counted twice in a run's setup; with the velocities zeroed and the particle forces held at
# zero, the last step's contact forces (elastic and friction history) are those of the state the
# dump records, for both.
velocity all set 0 0 0
fix freeze all setforce 0 0 0
run 0
thermo_style custom step ke f_wx0[1] f_wx1[1] f_wy0[2] f_wy1[2] f_wz0[3] f_wz1[3]
thermo_modify norm no format float %.17g
dump atoms all custom 1 final.dump id radius x y z
dump_modify atoms format "%d %.17g %.17g %.17g %.17g"
dump walls all local 1 walls.dump c_wc[1] c_wc[2] c_wc[3] c_wc[4] c_wc[5] c_wc[6]
dump_modify walls format "%.17g %.17g %.17g %.17g %.17g %.17g"
run 1
EOF2
( cd "$WORK" && liggghts -in in.hertz -log log.hertz >/dev/null )
"$GF" import liggghts "$WORK/final.dump" --wall-contacts "$WORK/walls.dump" --walls "$XLO,$XHI,$YLO,$YHI,$ZLO,$ZHI" \
  --out "$WORK/imported"
python3 "$HERE/compare_wall_loads.py" "$WORK/log.hertz" "$WORK/imported/summary.json" liggghts-thermo
