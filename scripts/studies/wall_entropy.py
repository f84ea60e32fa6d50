#!/usr/bin/python3
"""Mean entropy s = gamma p / rho^gamma - 1 next to a NACA 0012 wall, by distance band.

    /usr/bin/python3 scripts/studies/wall_entropy.py [--x0 0.2 --x1 0.45] SOLUTION.h5|DIR ...

(DIR: a folder holding solution.h5, such as a cycle of hymesh adapt.)

Inviscid flow ahead of the shocks is isentropic (s = 0 in the cases' free stream, rho = 1,
p = 1 / gamma), so whatever entropy lies along the wall between x0 and x1 (ahead of both shock
feet at M 0.8, alpha 1.25) was made by the discretization, mostly at the leading edge, and lowers
the total pressure the suction side expands from. Cells are taken by their vertex-mean centre and
its height above the NACA 0012 thickness formula with the closed-trailing-edge coefficient
(-0.1036), not above the polygon. Between x 0.2 and 0.45 that formula lies 4e-4 to 6.5e-4 chord
above the TMR definition the sharp case samples, so there the thinnest band holds the cells from
about 5e-4 to 2.5e-3 above the wall: the same cells for every mesh compared, not the first layers.
"""
import argparse
import os
import sys

import h5py
import numpy as np

GAMMA = 1.4
BANDS = (0.002, 0.01, 0.05)  # chords above the wall


def half_thickness(x):
    x = np.clip(x, 0.0, 1.0)
    return 0.6 * (0.2969 * np.sqrt(x) - 0.126 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)


def band_means(path, x0, x1):
    if os.path.isdir(path):  # a cycle folder of hymesh adapt, or hymesh solve's output folder
        path = os.path.join(path, "solution.h5")
    if not os.path.isfile(path):
        sys.exit(f"wall_entropy: {path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        sys.exit(f"wall_entropy: {path}: not an HDF5 file ({e})")
    with f:
        for key in ("fields/p", "fields/rho", "mesh/points", "mesh/cell_offsets", "mesh/cell_nodes"):
            if key not in f:
                sys.exit(f"wall_entropy: {path} has no {key} (not a hymesh solution file)")
        p = f["fields/p"][:, 0]
        rho = f["fields/rho"][:, 0]
        pts = f["mesh/points"][:]
        off = f["mesh/cell_offsets"][:]
        nodes = f["mesh/cell_nodes"][:]
    count = np.diff(off)
    cell = np.repeat(np.arange(len(count)), count)
    cx = np.bincount(cell, pts[nodes, 0]) / count
    cy = np.bincount(cell, pts[nodes, 1]) / count
    s = GAMMA * p / rho**GAMMA - 1.0
    row = {"cells": len(p)}
    for side, name in ((1.0, "upper"), (-1.0, "lower")):
        height = side * cy - half_thickness(cx)
        for band in BANDS:
            sel = (cx > x0) & (cx < x1) & (height > 0.0) & (height < band)
            row[f"{name} < {band}"] = float(np.mean(s[sel])) if sel.any() else float("nan")
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("solutions", nargs="+")
    ap.add_argument("--x0", type=float, default=0.2)
    ap.add_argument("--x1", type=float, default=0.45)
    a = ap.parse_args()
    if not a.x0 < a.x1:
        sys.exit(f"wall_entropy: need x0 < x1, got {a.x0} and {a.x1}")
    rows = [(path, band_means(path, a.x0, a.x1)) for path in a.solutions]
    keys = [k for k in rows[0][1] if k != "cells"]
    print("| solution | cells | " + " | ".join(f"mean s, {k}" for k in keys) + " |")
    print("|---|---|" + "---|" * len(keys))
    for path, row in rows:
        print(f"| {path} | {row['cells']} | " + " | ".join(f"{row[k]:.2e}" for k in keys) + " |")


if __name__ == "__main__":
    main()
