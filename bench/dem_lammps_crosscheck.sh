#!/usr/bin/env bash
# granforce DEM against LAMMPS on one scene, in one go (issue "Built-in DEM", bench section).
#
# Scene: N spheres (default 8000), radii in [0.5, 1], ν = 0.68, LSD k = 1e5, γ for e = 0.5 of the
# smallest pair, dt = t_c/50, six walls moved inward at constant speed to the box of ν (granforce
# --protocol pressure without --pressure), then relaxation to Ekin/Epot <= 1e-7. LAMMPS starts from
# granforce's initial configuration (a LAMMPS data file) with pair_style granular hooke,
# tangential linear_nohistory 0 0, damping velocity (f = k δ + γ δ̇, the same law) and six
# fix wall/gran/region planes moving exactly like granforce's walls.
#
# Reports ratios measured in this one run:
#   - MD particle-steps/s of the compression phase: granforce 1 thread vs LAMMPS serial, and
#     granforce 2 threads vs mpirun -np 2;
#   - time to static: granforce MD and FIRE vs LAMMPS damped MD (LAMMPS's granular pair style
#     tallies no potential energy, so LAMMPS stops at Ekin <= 1e-7 · Epot of granforce's static
#     packing: the same criterion with the other code's Epot);
#   - Ekin of both codes after each of the first 1000 steps: agreeing significant digits;
#   - the two-sample KS statistic of the two codes' wall-force distributions (LAMMPS's final dump
#     through `granforce import lammps`), and the import's wall force sums.
# Usage: bench/dem_lammps_crosscheck.sh [BUILD_DIR] [N] [WORK_DIR]
set -euo pipefail
BUILD=${1:-build}
N=${2:-8000}
WORK=${3:-/tmp/granforce-dem-lammps}
GF="$BUILD/bin/granforce"
[ -x "$GF" ] || { echo "no $GF: build granforce first" >&2; exit 1; }
if ! command -v lmp >/dev/null 2>&1; then
  echo "installing Debian's lammps" >&2
  apt-get install -y lammps >/dev/null
fi
mkdir -p "$WORK"
COMMON=(--particles "$N" --volume-fraction 0.68 --radius-ratio 2 --r-max 1 --law lsd --kn 1e5
        --restitution 0.5 --protocol pressure --seed 7 --quiet)

now() { date +%s.%N; }
echo "== granforce MD, 1 thread (writes the LAMMPS data file)" >&2
"$GF" dem "${COMMON[@]}" --relax md --threads 1 --lammps-data --trace-ke 1000 --out "$WORK/gf-md1"
echo "== granforce MD, 2 threads" >&2
"$GF" dem "${COMMON[@]}" --relax md --threads 2 --out "$WORK/gf-md2"
echo "== granforce FIRE, 2 threads" >&2
"$GF" dem "${COMMON[@]}" --relax fire --threads 2 --out "$WORK/gf-fire2"

# Parameters LAMMPS needs, from granforce's own summary and initial box.
read -r GAMMA DT COMP EPOT <<<"$(python3 - "$WORK/gf-md1/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
r = s["results"]
print(s["inputs"]["gamma"], r["dt"], r["compression_steps"], r["epot"])
EOF
)"
read -r XLO XHI <<<"$(awk '/xlo xhi/{print $1, $2}' "$WORK/gf-md1/initial.data")"
read -r FXLO FXHI <<<"$(awk -F' = ' '/^# box/{split($2,b," "); print b[1], b[2]}' "$WORK/gf-md1/wall-x0.csv")"
DIST=$(python3 -c "print(($FXLO) - ($XLO))")
SPEED=$(python3 -c "print(0.05 * 1.0 / (50 * $DT))")   # 0.05 r_max / t_c, granforce's default
KE_TARGET=$(python3 -c "print(1e-7 * $EPOT)")

cat >"$WORK/in.crosscheck" <<EOF
units lj
atom_style sphere
dimension 3
boundary f f f
newton off
comm_modify vel yes
read_data $WORK/gf-md1/initial.data
pair_style granular
pair_coeff * * hooke 1e5 $GAMMA tangential linear_nohistory 0 0 damping velocity
neighbor 0.15 bin
neigh_modify delay 0 every 1 check yes
timestep $DT
variable t equal step*dt
variable d equal "(v_t*$SPEED<$DIST)*v_t*$SPEED+(v_t*$SPEED>=$DIST)*$DIST"
variable md equal "-v_d"
region wx0 plane $XLO 0 0 1 0 0 side in move v_d NULL NULL units box
region wx1 plane $XHI 0 0 -1 0 0 side in move v_md NULL NULL units box
region wy0 plane 0 $XLO 0 0 1 0 side in move NULL v_d NULL units box
region wy1 plane 0 $XHI 0 0 -1 0 side in move NULL v_md NULL units box
region wz0 plane 0 0 $XLO 0 0 1 side in move NULL NULL v_d units box
region wz1 plane 0 0 $XHI 0 0 -1 side in move NULL NULL v_md units box
fix wx0 all wall/gran/region granular hooke 1e5 $GAMMA tangential linear_nohistory 0 0 damping velocity region wx0 contacts
fix wx1 all wall/gran/region granular hooke 1e5 $GAMMA tangential linear_nohistory 0 0 damping velocity region wx1 contacts
fix wy0 all wall/gran/region granular hooke 1e5 $GAMMA tangential linear_nohistory 0 0 damping velocity region wy0 contacts
fix wy1 all wall/gran/region granular hooke 1e5 $GAMMA tangential linear_nohistory 0 0 damping velocity region wy1 contacts
fix wz0 all wall/gran/region granular hooke 1e5 $GAMMA tangential linear_nohistory 0 0 damping velocity region wz0 contacts
fix wz1 all wall/gran/region granular hooke 1e5 $GAMMA tangential linear_nohistory 0 0 damping velocity region wz1 contacts
fix integ all nve/sphere
compute ke all ke
thermo_style custom step c_ke
thermo_modify format float %.17g norm no
thermo 1
run 1000
thermo 1000
run $((COMP - 1000))
variable ke equal c_ke
fix halt all halt 100 v_ke <= $KE_TARGET error continue
run 50000000
dump final all custom 1 $WORK/lammps-final.dump id radius x y z
dump_modify final format float %.17g
# LAMMPS's own wall forces: column 2-4 of each wall fix's per-atom contact array is the force the
# wall exerts on the particle; its sum along the wall's normal is the force on the wall.
compute fx0 all reduce sum f_wx0[2]
compute fx1 all reduce sum f_wx1[2]
compute fy0 all reduce sum f_wy0[3]
compute fy1 all reduce sum f_wy1[3]
compute fz0 all reduce sum f_wz0[4]
compute fz1 all reduce sum f_wz1[4]
thermo_style custom step c_fx0 c_fx1 c_fy0 c_fy1 c_fz0 c_fz1
thermo_modify format float %.17g norm no
run 0
EOF

echo "== LAMMPS serial" >&2
( cd "$WORK" && t0=$(now) && lmp -in in.crosscheck -log log.serial >/dev/null && t1=$(now) && echo "$t0 $t1" > time.serial )
echo "== LAMMPS mpirun -np 2 (compression phase only)" >&2
sed -e '/^fix halt/,$d' "$WORK/in.crosscheck" > "$WORK/in.np2"
( cd "$WORK" && mpirun --allow-run-as-root -np 2 lmp -in in.np2 -log log.np2 >/dev/null )

"$GF" import lammps "$WORK/lammps-final.dump" --kn 1e5 \
  --walls "$(awk -F' = ' '/^# box/{split($2,b," "); printf "%s,%s,%s,%s,%s,%s", b[1],b[2],b[3],b[4],b[5],b[6]}' "$WORK/gf-md1/wall-x0.csv")" \
  --out "$WORK/lammps-walls"

python3 - "$WORK" "$N" "$COMP" <<'EOF'
import json, math, re, sys
work, n, comp = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])

def loop_times(log):
    # "Loop time of T on P procs for S steps with N atoms"
    return [(float(m.group(1)), int(m.group(2))) for m in
            re.finditer(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", open(log).read())]

def thermo_ke(log, steps):
    out, on = {}, False
    for line in open(log):
        t = line.split()
        if t[:2] == ["Step", "c_ke"]:
            on = True
            continue
        if on and len(t) == 2 and t[0].isdigit():
            out[int(t[0])] = float(t[1])
        elif on and t and t[0] == "Loop":
            on = False
    return [out[k] for k in range(1, steps + 1) if k in out]

gf = {k: json.load(open(f"{work}/gf-{k}/summary.json"))["results"] for k in ("md1", "md2", "fire2")}
serial = loop_times(f"{work}/log.serial")
np2 = loop_times(f"{work}/log.np2")
lmp_comp_serial = sum(t for t, s in serial[:2]); lmp_comp_np2 = sum(t for t, s in np2[:2])
lmp_total = sum(t for t, s in serial)
rate = lambda steps, secs: steps * n / secs
r1 = rate(gf["md1"]["compression_steps"], gf["md1"]["compression_seconds"]) / rate(comp, lmp_comp_serial)
r2 = rate(gf["md2"]["compression_steps"], gf["md2"]["compression_seconds"]) / rate(comp, lmp_comp_np2)
print(f"MD particle-steps/s, granforce 1 thread / LAMMPS serial: {r1:.3g}")
print(f"MD particle-steps/s, granforce 2 threads / LAMMPS mpirun -np 2: {r2:.3g}")
print(f"time to static: LAMMPS damped MD {lmp_total:.1f} s; granforce MD {gf['md1']['wall_seconds']:.1f} s "
      f"(x{lmp_total / gf['md1']['wall_seconds']:.3g}); granforce FIRE 2 threads {gf['fire2']['wall_seconds']:.1f} s "
      f"(x{lmp_total / gf['fire2']['wall_seconds']:.3g})")
ke_l = thermo_ke(f"{work}/log.serial", 1000)
ke_g = [float(l.split(",")[1]) for l in open(f"{work}/gf-md1/ke-trace.csv") if l[0].isdigit()]
m = min(len(ke_l), len(ke_g))
worst = max(abs(a - b) / abs(b) for a, b in zip(ke_g[:m], ke_l[:m]) if b != 0)
print(f"Ekin over the first {m} steps: max relative difference {worst:.3g} "
      f"({-math.log10(max(worst, 1e-17)):.1f} significant digits)")

def forces(path):
    return [float(l.split(",")[3]) for l in open(path) if l[0].isdigit() or l[0] == "-"]
walls = ["x0", "x1", "y0", "y1", "z0", "z1"]
fa = sorted(f for w in walls for f in forces(f"{work}/gf-md1/wall-{w}.csv"))
fb = sorted(f for w in walls for f in forces(f"{work}/lammps-walls/wall-{w}.csv"))
ma, mb = sum(fa) / len(fa), sum(fb) / len(fb)
xa = [f / ma for f in fa]; xb = [f / mb for f in fb]
i = j = 0; d = 0.0
while i < len(xa) and j < len(xb):
    if xa[i] <= xb[j]: i += 1
    else: j += 1
    d = max(d, abs(i / len(xa) - j / len(xb)))
crit = 1.36 * math.sqrt((len(xa) + len(xb)) / (len(xa) * len(xb)))
print(f"KS statistic of f/<f> on the walls, granforce vs LAMMPS: D = {d:.4f} "
      f"(5% critical value for independent samples {crit:.4f}; n = {len(xa)}, {len(xb)})")
imp = json.load(open(f"{work}/lammps-walls/summary.json"))["results"]["wall_pressure"]
# The last thermo block of the serial log: step and LAMMPS's six wall forces.
last = None
for line in open(f"{work}/log.serial"):
    t = line.split()
    if t[:2] == ["Step", "c_fx0"]:
        last = "header"
    elif last == "header" and len(t) == 7:
        last = [abs(float(v)) for v in t[1:]]
lmp_f = dict(zip(walls, last)) if isinstance(last, list) else {}
worst_f = 0.0
for w in walls:
    a, b = imp[w]["force"], lmp_f.get(w, float("nan"))
    rel = abs(a - b) / b if b else float("nan")
    worst_f = max(worst_f, rel)
    print(f"wall {w}: import of the LAMMPS dump {a:.10g}, LAMMPS's fix wall/gran {b:.10g}, relative difference {rel:.3g}")
print(f"wall force sums, import vs LAMMPS: max relative difference {worst_f:.3g}")
EOF
