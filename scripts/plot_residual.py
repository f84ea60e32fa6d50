#!/usr/bin/python3
"""Plot the convergence history of a `hymesh solve` run: DIR/residual.csv -> DIR/residual.png.

Usage: /usr/bin/python3 scripts/plot_residual.py DIR
Left: residual norm (log scale) per iteration; right: CL and CD per iteration.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(folder):
    it, res, cl, cd = [], [], [], []
    with open(f"{folder}/residual.csv") as f:
        for row in csv.DictReader(f):
            it.append(int(row["iteration"]))
            res.append(max(float(row["residual"]), 1e-300))
            cl.append(float(row["cl"]))
            cd.append(float(row["cd"]))
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.semilogy(it, res)
    a.set_xlabel("iteration")
    a.set_ylabel("RMS density residual")
    a.grid(True, which="both", alpha=0.3)
    b.plot(it, cl, label="CL")
    b.plot(it, cd, label="CD")
    b.set_xlabel("iteration")
    b.grid(True, alpha=0.3)
    b.legend()
    fig.tight_layout()
    fig.savefig(f"{folder}/residual.png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
