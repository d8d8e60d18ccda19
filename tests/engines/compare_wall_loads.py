"""Compares each wall's load in a granforce import summary with the engine's own sum and fails
(exit 1) if any relative difference exceeds 1e-6.
  compare_wall_loads.py LOG SUMMARY lammps-thermo   LAMMPS log: the last thermo row of
      'Step v_ke c_lx0 c_lx1 c_ly0 c_ly1 c_lz0 c_lz1 ...' (sums of the force on the particles;
      the load of a hi wall is minus its sum)
  compare_wall_loads.py LOG SUMMARY liggghts-thermo LIGGGHTS log: the last row of
      'Step ... wx0[1] wx1[1] wy0[2] wy1[2] wz0[3] wz1[3]' (LIGGGHTS prints f_wx0[1] so; force on each mesh: the
      load of a lo wall is minus it)
  compare_wall_loads.py LOG SUMMARY granforce-deck  the log of `granforce export lammps`'s deck: the
      last row of 'Step c_ke v_epot v_ratio v_loadx0 ... v_loadz1' (the loads themselves); also
      checks Ekin/Epot <= the scene's epsilon and LAMMPS's Epot = sum f^2/2k against granforce's
      Epot of the imported packing (1e-6; the two differ by the dashpot's share, ~ Ekin)"""
import json
import sys

log, summary, kind = sys.argv[1:4]
walls = ["x0", "x1", "y0", "y1", "z0", "z1"]
header, last = None, None
for line in open(log):
    t = line.split()
    if t and t[0] == "Step":
        header = t
        continue
    if header and len(t) == len(header) and t[0].isdigit():
        last = dict(zip(header, t))
if last is None:
    sys.exit("no thermo rows in " + log)
engine = {}
for k, w in enumerate(walls):
    if kind == "granforce-deck":
        engine[w] = float(last["v_load" + w])
    elif kind == "lammps-thermo":
        v = float(last["c_l" + w])
        engine[w] = -v if w.endswith("1") else v
    else:
        v = float(last["w%s[%d]" % (w, k // 2 + 1)])
        engine[w] = v if w.endswith("1") else -v
imp = json.load(open(summary))["wall_pressure"]
worst = 0.0
print("wall  import (granforce)        engine's own sum          relative difference  contacts")
for w in walls:
    a, b = imp[w]["force"], engine[w]
    rel = abs(a - b) / abs(b)
    worst = max(worst, rel)
    print("%-4s  %-24.17g  %-24.17g  %-19.3g  %d" % (w, a, b, rel, imp[w]["contacts"]))
extra = {k: last[k] for k in last if k in ("c_ke", "c_tz0", "KinEng", "v_ratio", "v_epot")}
if extra:
    print("engine's last row:", ", ".join("%s = %s" % kv for kv in extra.items()))
print("max relative difference %.3g (tolerance 1e-6)" % worst)
ok = worst <= 1e-6
if kind == "granforce-deck":
    scene = json.load(open(sys.argv[4]))
    ratio = float(last["v_ratio"])
    epot_l, epot_g = float(last["v_epot"]), json.load(open(summary))["results"]["epot"]
    rel = abs(epot_l - epot_g) / epot_g
    print("LAMMPS: Ekin/Epot = %.3g (epsilon %.3g); Epot LAMMPS %.12g, granforce %.12g, relative difference %.3g"
          % (ratio, scene["epsilon"], epot_l, epot_g, rel))
    ok = ok and ratio <= scene["epsilon"] and rel <= 1e-6
sys.exit(0 if ok else 1)
