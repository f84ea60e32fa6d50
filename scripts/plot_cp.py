#!/usr/bin/python3
"""Plot the wall pressure coefficient of a `hymesh solve` run: DIR/wall_cp.csv -> DIR/wall_cp.png.

Usage: /usr/bin/python3 scripts/plot_cp.py DIR
One curve per wall marker, -Cp upward (the aerodynamic convention).
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(folder):
    data = defaultdict(lambda: ([], []))
    with open(f"{folder}/wall_cp.csv") as f:
        for row in csv.DictReader(f):
            xs, cps = data[row["marker"]]
            xs.append(float(row["x"]))
            cps.append(float(row["cp"]))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for marker, (xs, cps) in sorted(data.items()):
        ax.plot(xs, cps, ".", markersize=3, label=marker)
    ax.invert_yaxis()
    ax.set_xlabel("x")
    ax.set_ylabel("Cp (negative up)")
    ax.grid(True, alpha=0.3)
    if data:
        ax.legend()
    ax.set_title("wall pressure coefficient")
    fig.tight_layout()
    fig.savefig(f"{folder}/wall_cp.png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
