#!/usr/bin/python3
"""Shock of every cycle of a ramp30 adaptation loop against oblique-shock theory.

Usage: /usr/bin/python3 scripts/studies/adapt_ramp_shock.py DIR [--json OUT] [--y-lo 0.15] [--y-hi 0.7]

DIR is the output of `hymesh adapt cases/ramp30 -o DIR`; each DIR/cycle-K/ holds solution.vtu
(cell pressure) and wall_cp.csv. For each cycle:
  shock angle   on horizontal rows of cells between y_lo and y_hi (below the point where the
                expansion from the ramp's upper end reaches the shock, y ~ 0.8), the x where the
                pressure crosses the mean of p1 and the theoretical p2 (linear between cell
                centres); a least-squares line through them gives the angle from the x-axis.
  p2/p1         mean wall pressure on the ramp between x_lo and x_hi (Cp to p/p1).
  thickness     per row, the distance between the 10% and 90% crossings of the theoretical jump,
                taken normal to the fitted shock (times sin beta); in cells: that distance over
                the mean sqrt(area) of the cells whose pressure lies inside the jump on the rows.
Theory (facts.md, theta-beta-Mach, M 3, 30 deg): beta 52.0138 deg, p2/p1 6.35588.
"""
import argparse
import csv
import json
import math
import os
import re

import meshio
import numpy as np

GAMMA = 1.4
BETA_THEORY = 52.0138
P_RATIO_THEORY = 6.35588


def cell_arrays(path):
    m = meshio.read(path)
    centres, pressure, area = [], [], []
    for block, data in zip(m.cells, m.cell_data["p"]):
        for cell, p in zip(block.data, data):
            xy = m.points[cell, :2]
            x, y = xy[:, 0], xy[:, 1]
            a = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
            centres.append(xy.mean(axis=0))
            pressure.append(float(np.ravel(p)[0]))
            area.append(a)
    return np.array(centres), np.array(pressure), np.array(area)


def crossing(x, p, level):
    hits = np.nonzero((p[:-1] < level) & (p[1:] >= level))[0]
    if len(hits) == 0:
        return None
    k = hits[0]
    t = (level - p[k]) / (p[k + 1] - p[k])
    return x[k] + t * (x[k + 1] - x[k])


def measure(folder, a):
    centres, pressure, area = cell_arrays(os.path.join(folder, "solution.vtu"))
    p1 = 1.0 / GAMMA
    p2 = P_RATIO_THEORY * p1
    ys = np.linspace(a.y_lo, a.y_hi, 23)
    half = 0.25 * (ys[1] - ys[0])
    xs_mid, ys_mid, widths, sizes = [], [], [], []
    for y in ys:
        sel = np.abs(centres[:, 1] - y) < half
        if sel.sum() < 4:
            continue
        order = np.argsort(centres[sel, 0])
        x = centres[sel, 0][order]
        p = pressure[sel][order]
        xm = crossing(x, p, 0.5 * (p1 + p2))
        x10 = crossing(x, p, p1 + 0.1 * (p2 - p1))
        x90 = crossing(x, p, p1 + 0.9 * (p2 - p1))
        if xm is None:
            continue
        xs_mid.append(xm)
        ys_mid.append(y)
        if x10 is not None and x90 is not None and x90 > x10:
            widths.append(x90 - x10)
            inside = (p > p1 + 0.1 * (p2 - p1)) & (p < p1 + 0.9 * (p2 - p1))
            if inside.any():
                sizes.append(np.sqrt(area[sel][order][inside]).mean())
    if len(xs_mid) < 3:
        return {"error": "fewer than 3 rows cross the shock"}
    slope = np.polyfit(ys_mid, xs_mid, 1)[0]  # dx/dy
    beta = math.degrees(math.atan2(1.0, slope))
    wall = []
    with open(os.path.join(folder, "wall_cp.csv")) as f:
        for row in csv.DictReader(f):
            x = float(row["x"])
            if a.x_lo < x < a.x_hi and float(row["y"]) > 0.01:
                wall.append(float(row["cp"]))
    plateau = 1.0 + np.mean(wall) * 0.5 * GAMMA * a.mach**2 if wall else float("nan")
    s = math.sin(math.radians(beta))
    normal_width = float(np.mean(widths)) * s if widths else float("nan")
    size = float(np.mean(sizes)) if sizes else float("nan")
    return {
        "shock_angle_deg": beta,
        "shock_angle_error_deg": beta - BETA_THEORY,
        "shock_rows": len(xs_mid),
        "p2_p1": plateau,
        "p2_p1_error_percent": 100.0 * (plateau / P_RATIO_THEORY - 1.0),
        "wall_faces": len(wall),
        "shock_thickness": normal_width,
        "shock_cell_size": size,
        "shock_thickness_cells": normal_width / size if sizes else float("nan"),
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("folder")
    ap.add_argument("--json")
    ap.add_argument("--mach", type=float, default=3.0)
    ap.add_argument("--y-lo", type=float, default=0.15)
    ap.add_argument("--y-hi", type=float, default=0.7)
    ap.add_argument("--x-lo", type=float, default=0.6, help="ramp wall range for p2/p1")
    ap.add_argument("--x-hi", type=float, default=0.95)
    a = ap.parse_args()
    rp = os.path.join(a.folder, "report.json")
    if os.path.exists(rp):
        cycles = json.load(open(rp))["cycles"]
    else:  # a loop still running: the cycles written so far
        cycles = []
        for name in sorted(os.listdir(a.folder)):
            if re.fullmatch(r"cycle-\d+", name) and os.path.exists(os.path.join(a.folder, name, "report.json")):
                cycles.append(json.load(open(os.path.join(a.folder, name, "report.json"))))
        cycles.sort(key=lambda c: c["cycle"])
    rows = []
    for c in cycles:
        d = os.path.join(a.folder, f"cycle-{c['cycle']}")
        m = measure(d, a)
        m.update({"cycle": c["cycle"], "cells": c["cells"], "converged": c["converged"]})
        rows.append(m)
    print(f"theory: shock angle {BETA_THEORY} deg, p2/p1 {P_RATIO_THEORY}")
    print("cycle  cells  beta_deg  err_deg   p2/p1   err_%  thickness  cells_across  converged")
    for r in rows:
        if "error" in r:
            print(f"{r['cycle']:5d} {r['cells']:6d}  {r['error']}")
            continue
        print(f"{r['cycle']:5d} {r['cells']:6d}  {r['shock_angle_deg']:8.3f} {r['shock_angle_error_deg']:+7.3f}"
              f"  {r['p2_p1']:6.3f} {r['p2_p1_error_percent']:+6.2f}  {r['shock_thickness']:9.4f}"
              f"  {r['shock_thickness_cells']:12.2f}  {r['converged']}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"theory": {"shock_angle_deg": BETA_THEORY, "p2_p1": P_RATIO_THEORY},
                       "cycles": rows}, f, indent=2)


if __name__ == "__main__":
    main()
