#!/usr/bin/python3
"""Measure the oblique shock of a ramp30 run: shock angle and plateau pressure ratio.

Usage: /usr/bin/python3 scripts/studies/ramp_shock.py DIR [--mach 3] [--corner 0.5] [--angle 30]

Reads DIR/solution.vtu (pressure per cell) and DIR/wall_cp.csv. The shock position on each
horizontal row of cells between y_lo and y_hi is where the pressure crosses the mean of the
free-stream and theoretical post-shock values (linear interpolation between cell centres); a
least-squares line through those points gives the shock angle. The plateau is the mean wall
pressure on the ramp away from the corner and the outflow. Prints JSON.
"""
import argparse
import csv
import json
import math

import meshio
import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("folder")
    ap.add_argument("--mach", type=float, default=3.0)
    ap.add_argument("--corner", type=float, default=0.5)
    ap.add_argument("--angle", type=float, default=30.0)
    ap.add_argument("--y-lo", type=float, default=0.2)
    ap.add_argument("--y-hi", type=float, default=1.0)
    a = ap.parse_args()
    g = 1.4
    m = meshio.read(f"{a.folder}/solution.vtu")
    centres, pressure = [], []
    for block, data in zip(m.cells, m.cell_data["p"]):
        for cell, p in zip(block.data, data):
            centres.append(m.points[cell, :2].mean(axis=0))
            pressure.append(p)
    centres = np.array(centres)
    pressure = np.array(pressure)
    p1 = 1.0 / g
    p2_theory = 6.35588 * p1
    level = 0.5 * (p1 + p2_theory)
    # Rows: bin the cell centres by y.
    ys = np.linspace(a.y_lo, a.y_hi, 25)
    dy = 0.5 * (ys[1] - ys[0])
    xs_shock, ys_shock = [], []
    for y in ys:
        sel = np.abs(centres[:, 1] - y) < dy * 0.5
        if sel.sum() < 4:
            continue
        order = np.argsort(centres[sel, 0])
        x = centres[sel, 0][order]
        p = pressure[sel][order]
        yy = centres[sel, 1][order]
        hits = np.nonzero((p[:-1] < level) & (p[1:] >= level))[0]
        if len(hits) == 0:
            continue
        k = hits[0]
        t = (level - p[k]) / (p[k + 1] - p[k])
        xs_shock.append(x[k] + t * (x[k + 1] - x[k]))
        ys_shock.append(yy[k] + t * (yy[k + 1] - yy[k]))
    slope = np.polyfit(ys_shock, xs_shock, 1)[0]  # dx/dy
    beta = math.degrees(math.atan2(1.0, slope))
    wall = []
    with open(f"{a.folder}/wall_cp.csv") as f:
        for row in csv.DictReader(f):
            x = float(row["x"])
            if a.corner + 0.2 < x < 1.4:
                wall.append(float(row["cp"]))
    q_over_p = 0.5 * g * a.mach**2
    plateau = 1.0 + np.mean(wall) * q_over_p
    print(json.dumps({
        "shock_angle_deg": beta,
        "shock_angle_theory_deg": 52.0138,
        "shock_angle_error_deg": beta - 52.0138,
        "shock_points": len(xs_shock),
        "plateau_p2_p1": plateau,
        "plateau_theory": 6.35588,
        "plateau_error_percent": 100.0 * (plateau / 6.35588 - 1.0),
        "wall_faces_averaged": len(wall),
    }, indent=2))


if __name__ == "__main__":
    main()
