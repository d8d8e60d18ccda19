#!/usr/bin/env python3
"""Make a packing, analyse its six walls, and plot <n> against delta_alpha/mu_P (the reference
paper's Fig. 7) with the CLT line, using the granforce module.

    PYTHONPATH=build/python python3 examples/packing_walls.py [--particles N] [--out n_delta.png]

Without matplotlib (or with --out "") it prints the table instead of plotting it.
"""

import argparse

import numpy as np

import granforce as gf

parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("--particles", type=int, default=2000)
parser.add_argument("--volume-fraction", type=float, default=0.68)
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--threads", type=int, default=2)
parser.add_argument("--out", default="n_delta.png", help='figure file ("": print the table instead)')
args = parser.parse_args()

packing = gf.make_packing(particles=args.particles, volume_fraction=args.volume_fraction, seed=args.seed,
                          threads=args.threads)
results = packing["summary"]["results"]
print("packing: N = %d, nu = %.4f, z = %.3f" % (results["particles"], results["volume_fraction"],
                                                  results["mean_coordination"]))
walls = list(packing["walls"].values())
print("walls:", ", ".join("%s %d contacts" % (name, len(f)) for name, f in packing["walls"].items()))

# R*_max must leave cell centres on each wall (contacts at least R_max from every edge), and the
# walls of a small packing are small: stay below each wall's deepest contact.
deepest = min(np.minimum.reduce([f.x, f.lx - f.x, f.y, f.ly - f.y]).max() for f in walls)
r_max = min(6.0, 0.95 * deepest / walls[0].r_max)
res = gf.analyze(walls, r_min=1, r_max=r_max, r_step=0.25, alpha=0, cells="paper", seed=args.seed)
s = res["n_delta_exponent"]
t = res["sigma_r_exponent"]


def interval(e):
    """ "[lo, hi]", or why there is none (null ends: unbounded, or no interval)."""
    if e["ci_low"] is None or e["ci_high"] is None:
        return "(no finite interval: %s)" % (e["no_interval"] or "unbounded")
    return "95%% CI [%.3f, %.3f]" % (e["ci_low"], e["ci_high"])


print("<n> ~ (delta/mu_P)^s:  s = %.3f  %s  (CLT -2)" % (s["value"], interval(s)))
print("sigma_P/mu_P ~ R*^t:   t = %.3f  %s  (CLT -1)" % (t["value"], interval(t)))

radii = res["radii"]  # per-R columns, numpy arrays
try:
    if not args.out:
        raise ImportError("no figure asked for")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:
    print("no figure (%s); the table instead:" % e)
    print("%8s %12s %12s %12s" % ("R*", "<n>", "delta/mu_P", "CLT"))
    for row in zip(radii["r_star"], radii["mean_n"], radii["delta_rel"], radii["clt_delta_rel"]):
        print("%8.3f %12.4g %12.4g %12.4g" % row)
else:
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.loglog(radii["delta_rel"], radii["mean_n"], "o", label="measured, s = %.2f" % s["value"])
    ax.loglog(radii["clt_delta_rel"], radii["mean_n"], "-", label="CLT (eq. 9), s = -2")
    ax.set_xlabel(r"$\delta_\alpha / \mu_P$")
    ax.set_ylabel(r"$\langle n \rangle$")
    ax.set_title("N = %d, nu = %.2f, six walls" % (args.particles, args.volume_fraction))
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print("figure:", args.out)
print("mean force per wall:", np.round([f.force.mean() for f in walls], 4))
