#!/usr/bin/env bash
# End to end (issue 11 item 5): granforce export lammps -> mpirun -np 2 lmp -in in.granforce ->
# granforce import lammps final.dump --scene scene.json. The deck must end static (Ekin/Epot <=
# epsilon), the import must take walls, law and columns from scene.json, each wall's load must
# match LAMMPS's own sum to 1e-6, and LAMMPS's Epot (sum f^2/2k) granforce's Epot of the imported
# packing to 1e-6.
# Usage: lammps_export_roundtrip.sh GRANFORCE WORK_DIR [N] [RANKS]
set -euo pipefail
GF=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
WORK=$2
N=${3:-200}
RANKS=${4:-2}
HERE=$(cd "$(dirname "$0")" && pwd)
. "$HERE/common.sh"
need_engine lmp lammps
need_engine mpirun openmpi-bin
rm -rf "$WORK"
"$GF" export lammps --particles "$N" --growth-steps 3000 --epsilon 1e-6 --seed 2 --out "$WORK"
( cd "$WORK" && mpirun -np "$RANKS" lmp -in in.granforce -log log.lammps >lammps.out )
grep '^granforce:' "$WORK/lammps.out"
"$GF" import lammps "$WORK/final.dump" --scene "$WORK/scene.json" --out "$WORK/imported"
python3 "$HERE/compare_wall_loads.py" "$WORK/log.lammps" "$WORK/imported/summary.json" granforce-deck "$WORK/scene.json"
