"""Six ASCII STL planes (two triangles each) on the faces of a box, 10 % wider than the face, for
LIGGGHTS mesh walls: wall_meshes.py DIR xlo xhi ylo yhi zlo zhi -> DIR/w{x,y,z}{0,1}.stl."""
import os
import sys

d = sys.argv[1]
b = [float(v) for v in sys.argv[2:8]]
for ax in range(3):
    u, v = [a for a in range(3) if a != ax]
    pad = [0.05 * (b[2 * a + 1] - b[2 * a]) for a in range(3)]
    for side in (0, 1):
        c = b[2 * ax + side]
        corners = []
        for s, t in ((0, 0), (1, 0), (1, 1), (0, 1)):
            p = [0.0, 0.0, 0.0]
            p[ax] = c
            p[u] = b[2 * u + s] + (pad[u] if s else -pad[u])
            p[v] = b[2 * v + t] + (pad[v] if t else -pad[v])
            corners.append(p)
        name = "w%s%d" % ("xyz"[ax], side)
        with open(os.path.join(d, name + ".stl"), "w") as f:
            f.write("solid %s\n" % name)
            for tri in ((0, 1, 2), (0, 2, 3)):
                f.write(" facet normal 0 0 0\n  outer loop\n")
                for i in tri:
                    f.write("   vertex %.17g %.17g %.17g\n" % tuple(corners[i]))
                f.write("  endloop\n endfacet\n")
            f.write("endsolid %s\n" % name)
