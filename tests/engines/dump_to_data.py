"""A granforce packing.dump (ITEM: ATOMS id type radius x y z vx vy vz) as a LAMMPS/LIGGGHTS
atom_style sphere/granular data file (id type diameter density x y z), density 1, at rest.
  dump_to_data.py DUMP DATA [MARGIN]   MARGIN widens the simulation box beyond the dump's bounds
  (the walls), for engines whose mesh walls must lie inside the box."""
import sys

src, dst = sys.argv[1], sys.argv[2]
margin = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
lines = open(src).read().splitlines()
n = int(lines[3])
bounds = [lines[5 + a].split() for a in range(3)]
cols = lines[8].split()[2:]
assert cols[:6] == ["id", "type", "radius", "x", "y", "z"], cols
with open(dst, "w") as f:
    f.write("granforce packing.dump as a data file\n\n%d atoms\n1 atom types\n\n" % n)
    for a, name in enumerate("xyz"):
        lo, hi = float(bounds[a][0]) - margin, float(bounds[a][1]) + margin
        f.write("%.17g %.17g %slo %shi\n" % (lo, hi, name, name))
    f.write("\nAtoms # sphere\n\n")
    for row in lines[9:9 + n]:
        t = row.split()
        f.write("%s 1 %.17g 1 %s %s %s\n" % (t[0], 2 * float(t[2]), t[3], t[4], t[5]))
