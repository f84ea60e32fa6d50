#!/usr/bin/python3
"""Where a NACA 0012 mesh puts its cells: counts by cell centroid in fixed regions round the
airfoil (chord 1, leading edge at the origin) and by distance from mid-chord (docs/adaptation.md).

Usage:
  /usr/bin/python3 scripts/studies/cells_by_box.py MESH_OR_CYCLE_DIR [MESH_OR_CYCLE_DIR ...]

Each argument is a mesh.h5 (hymesh's HDF5 mesh) or a folder holding one (a `hymesh adapt`
cycle-K/). Prints one Markdown table, one column per mesh. The regions overlap only where said:
"within 1.5 chords" contains the boxes above it.
"""
import os
import sys

import h5py
import numpy as np

# name: (x min, x max, y min, y max); centroids strictly inside.
BOXES = [
    ("leading edge, x < 0.1, |y| < 0.15", (-0.2, 0.1, -0.15, 0.15)),
    ("upper, x 0.1-0.45, y 0-0.3 (ahead of the shock)", (0.1, 0.45, 0.0, 0.3)),
    ("upper shock, x 0.45-0.75, y 0-0.5", (0.45, 0.75, 0.0, 0.5)),
    ("upper aft, x 0.75-1, y 0-0.3", (0.75, 1.0, 0.0, 0.3)),
    ("lower, x 0.1-1, y -0.3-0", (0.1, 1.0, -0.3, 0.0)),
    ("near wake, x 1-2, |y| < 0.1", (1.0, 2.0, -0.1, 0.1)),
]
RINGS = [(0.0, 1.5), (1.5, 3.0), (3.0, 10.0), (10.0, 30.0), (30.0, 1e9)]


def centroids(path):
    if os.path.isdir(path):
        path = os.path.join(path, "mesh.h5")
    if not os.path.isfile(path):
        sys.exit(f"cells_by_box.py: {path}: no such mesh file")
    try:
        with h5py.File(path, "r") as f:
            pts = f["mesh/points"][:]
            off = f["mesh/cell_offsets"][:]
            nodes = f["mesh/cell_nodes"][:]
    except (OSError, KeyError) as e:
        sys.exit(f"cells_by_box.py: {path}: not a hymesh HDF5 mesh ({e})")
    count = np.diff(off)
    n = len(count)
    cell = np.repeat(np.arange(n), count)
    cx = np.bincount(cell, pts[nodes, 0], n) / count
    cy = np.bincount(cell, pts[nodes, 1], n) / count
    return cx, cy


def main():
    paths = sys.argv[1:]
    if not paths or any(p in ("-h", "--help") for p in paths):
        print(__doc__)
        return 0 if paths else 2
    rows = {}
    for p in paths:
        cx, cy = centroids(p)
        counts = []
        for _, (x0, x1, y0, y1) in BOXES:
            counts.append(int(np.sum((cx > x0) & (cx < x1) & (cy > y0) & (cy < y1))))
        r = np.hypot(cx - 0.5, cy)
        for a, b in RINGS:
            counts.append(int(np.sum((r > a) & (r <= b))))
        counts.append(len(cx))
        rows[p] = counts
    labels = [name for name, _ in BOXES]
    labels += [f"{a:g}-{b:g} chords from mid-chord" if b < 1e8 else f"beyond {a:g} chords" for a, b in RINGS]
    labels[len(BOXES)] = "within 1.5 chords of mid-chord"
    labels.append("all")
    print("| region | " + " | ".join(paths) + " |")
    print("|---|" + "---|" * len(paths))
    for i, name in enumerate(labels):
        print(f"| {name} | " + " | ".join(f"{rows[p][i]:,}" for p in paths) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
