#!/usr/bin/env python3
# Overlap distribution of a LAMMPS-style packing dump written by granforce dem (packing.dump or
# last-good.dump): pair and wall overlaps, quantiles in units of r_min (dem/NOTES.md, radius ratio 3).
#   python3 bench/dem_overlaps.py DUMP [R_MIN]   (pure Python, a cell search of width 2 r_max = 2)
import sys, math, collections
def read(path):
    L=open(path).read().split('\n'); i=0; box=[]; atoms=[]
    while i<len(L):
        if L[i].startswith('ITEM: BOX'):
            box=[tuple(map(float,L[i+k].split()[:2])) for k in (1,2,3)]; i+=4; continue
        if L[i].startswith('ITEM: ATOMS'):
            cols=L[i].split()[2:]; i+=1
            while i<len(L) and L[i].strip():
                v=L[i].split(); d=dict(zip(cols,v)); atoms.append((float(d['x']),float(d['y']),float(d['z']),float(d['radius']))); i+=1
            continue
        i+=1
    return box, atoms
box, at = read(sys.argv[1]); rmin=float(sys.argv[2]) if len(sys.argv)>2 else 1/3
h=2.0; cells=collections.defaultdict(list)
for k,(x,y,z,r) in enumerate(at): cells[(int(x//h),int(y//h),int(z//h))].append(k)
ov=[]; kinds=collections.Counter()
for (cx,cy,cz),ks in cells.items():
    for dx in (-1,0,1):
        for dy in (-1,0,1):
            for dz in (-1,0,1):
                for j in cells.get((cx+dx,cy+dy,cz+dz),[]):
                    for i in ks:
                        if j<=i: continue
                        a=at[i]; b=at[j]; d=math.dist(a[:3],b[:3]); o=a[3]+b[3]-d
                        if o>0: ov.append((o,min(a[3],b[3]),max(a[3],b[3])))
wall=[]
for (x,y,z,r) in at:
    for q,(lo,hi) in zip((x,y,z),box):
        for g in (q-lo,hi-q):
            if r-g>0: wall.append(r-g)
ov.sort(); n=len(ov); rv=sum(a[3] for a in at)
print("file", sys.argv[1]); print("particles", len(at), "pair contacts", n, "wall contacts", len(wall))
V=1
for lo,hi in box: V*=hi-lo
print("nu(current radii) = %.4f" % (4/3*math.pi*sum(a[3]**3 for a in at)/V))
for q in (0.5,0.9,0.99,0.999,1.0):
    o=ov[min(n-1,int(q*n))]; print("pair overlap quantile %.3f: delta = %.4f = %.3f r_min (pair radii %.3f, %.3f)"%(q,o[0],o[0]/rmin,o[1],o[2]))
print("mean overlap %.4f; max wall overlap %.4f"%(sum(o[0] for o in ov)/n, max(wall)))
big=[o for o in ov if o[0]>0.5*rmin]
print("pairs with delta > 0.5 r_min:", len(big), " of which smaller sphere < 0.5 r_max:", sum(1 for o in big if o[1]<0.5))
print("delta / smaller radius: max %.3f" % max(o[0]/o[1] for o in ov))
