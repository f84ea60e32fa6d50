#!/usr/bin/python3
"""How much of a NACA 0012 drag sequence's level-to-level change the blunt trailing-edge base
carries (the drag study of docs/adaptation.md).

The base is the flat closing segment of the blunt polygon (x = 1, thickness 0.00252). In an Euler
solution its pressure is set by the separated-looking base flow that numerical dissipation makes,
so it may converge erratically while the rest of the wall converges smoothly.

Usage:
  /usr/bin/python3 scripts/studies/adapt_base_drag.py LOOP_DIR [LOOP_DIR ...] [--json OUT.json]

Each LOOP_DIR is a `hymesh adapt` output (cycle-K/ with mesh.h5, wall_cp.csv, report.json). For
every cycle the wall Cp (wall_cp.csv, one row per wall face, at the face centre) is matched to the
mesh's wall edges (mesh.h5), and the pressure drag -sum Cp (n . d) L / chord is split into the base
(edges on x = x_max of the wall) and the rest; n is the body's outward normal, d the free-stream
direction. The full integral is checked against the cycle's reported CD.
"""
import argparse
import csv
import json
import math
import os

import h5py
import numpy as np


def wall_drag(cycle_dir, alpha_deg):
    with h5py.File(os.path.join(cycle_dir, "mesh.h5")) as f:
        pts = f["mesh/points"][:]
        bnd = f["mesh/boundary"][:]
        markers = [m.decode() if isinstance(m, bytes) else str(m) for m in f["mesh/markers"][:]]
    wall = markers.index("wall")
    edges = bnd[bnd[:, 2] == wall]
    a, b = pts[edges[:, 0]], pts[edges[:, 1]]
    mid = 0.5 * (a + b)
    rows = list(csv.DictReader(open(os.path.join(cycle_dir, "wall_cp.csv"))))
    rows = [r for r in rows if r["marker"] == "wall"]
    xy = np.array([[float(r["x"]), float(r["y"])] for r in rows])
    cp = np.array([float(r["cp"]) for r in rows])
    if len(xy) != len(mid):
        raise SystemExit(f"{cycle_dir}: {len(xy)} Cp rows for {len(mid)} wall edges")
    # Match rows to edges by the face centre (sorted lexicographically, then checked). x is
    # rounded first: the CSV's 10 digits would otherwise swap an upper and a lower face whose
    # centres differ in x only in the last digits (walls split on the loop's curve).
    order_e = np.lexsort((mid[:, 1], np.round(mid[:, 0], 7)))
    order_r = np.lexsort((xy[:, 1], np.round(xy[:, 0], 7)))
    gap = np.abs(mid[order_e] - xy[order_r]).max()
    if gap > 1e-8:
        raise SystemExit(f"{cycle_dir}: Cp rows do not match the wall edges (gap {gap:.3g})")
    cp_e = np.empty(len(mid))
    cp_e[order_e] = cp[order_r]
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    # The domain is left of a -> b, so the body's outward normal (into the fluid) is the left one.
    n = np.stack([-d[:, 1], d[:, 0]], axis=1) / length[:, None]
    t = math.radians(alpha_deg)
    drag_dir = np.array([math.cos(t), math.sin(t)])
    chord = pts[np.unique(edges[:, :2])][:, 0].ptp()
    contrib = -cp_e * (n @ drag_dir) * length / chord
    xmax = pts[np.unique(edges[:, :2])][:, 0].max()
    base = (np.abs(a[:, 0] - xmax) < 1e-12) & (np.abs(b[:, 0] - xmax) < 1e-12)
    xm = mid[:, 0] / chord
    upper = mid[:, 1] > 0
    regions = {"leading edge (x < 0.1)": (xm < 0.1) & ~base,
               "upper 0.1-0.9": (xm >= 0.1) & (xm < 0.9) & upper & ~base,
               "lower 0.1-0.9": (xm >= 0.1) & (xm < 0.9) & ~upper & ~base,
               "trailing edge (x > 0.9, no base)": (xm >= 0.9) & ~base,
               "base": base}
    return {"cd_wall": float(contrib.sum()), "cd_base": float(contrib[base].sum()),
            "regions": {k: float(contrib[m].sum()) for k, m in regions.items()},
            "base_faces": int(base.sum()),
            # A sharp trailing edge has no base edge: no mean Cp to give.
            "base_cp_mean": float(np.average(cp_e[base], weights=length[base])) if base.any() else float("nan"),
            "wall_faces": int(len(mid))}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("loops", nargs="+")
    ap.add_argument("--alpha", type=float, default=1.25)
    ap.add_argument("--json")
    ap.add_argument("--regions", action="store_true",
                    help="also split CD by wall region (leading edge, upper, lower, trailing edge, base)")
    a = ap.parse_args()
    out = {}
    for loop in a.loops:
        cycles = sorted((int(n.split("-")[1]), os.path.join(loop, n)) for n in os.listdir(loop)
                        if n.startswith("cycle-") and os.path.exists(os.path.join(loop, n, "report.json")))
        res = []
        print(f"{loop}:")
        print("| cycle | cells | wall faces | CD (report) | CD (Cp integral) | base CD (counts) | base mean Cp | "
              "CD - base (counts) | dCD (counts) | d base (counts) |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        prev = None
        for k, d in cycles:
            r = json.load(open(os.path.join(d, "report.json")))
            w = wall_drag(d, a.alpha)
            w.update(cycle=k, cells=r["cells"], cd=r["cd"])
            dcd = f"{(w['cd'] - prev['cd']) / 1e-4:+.2f}" if prev else "-"
            dbase = f"{(w['cd_base'] - prev['cd_base']) / 1e-4:+.2f}" if prev else "-"
            print(f"| {k} | {w['cells']} | {w['wall_faces']} | {w['cd']:.6f} | {w['cd_wall']:.6f} | "
                  f"{w['cd_base'] / 1e-4:.2f} | {w['base_cp_mean']:.4f} | {(w['cd'] - w['cd_base']) / 1e-4:.2f} "
                  f"| {dcd} | {dbase} |")
            res.append(w)
            prev = w
        if a.regions and res:
            names = list(res[0]["regions"])
            print("\n| cycle | cells | " + " | ".join(names) + " |")
            print("|---|---|" + "---|" * len(names))
            for w in res:
                print(f"| {w['cycle']} | {w['cells']} | "
                      + " | ".join(f"{w['regions'][n] / 1e-4:.2f}" for n in names) + " |")
        out[loop] = res
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=2)


if __name__ == "__main__":
    main()
