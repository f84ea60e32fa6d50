#!/usr/bin/python3
"""Log-log plots of a `hymesh mms` report: one PNG per mesh family.

Usage: /usr/bin/python3 scripts/plot_mms.py DIR/report.json [OUTDIR]

For each family, DIR/<family>.png shows the discretization error of every conserved variable
(L2 solid, Linf dashed) against the mesh size h, each normalised by its value on the coarsest
mesh so that the four variables share one axis, with reference slopes of the scheme's order.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

VARIABLES = ["rho", "rhou", "rhov", "rhoE"]
LABELS = {"rho": r"$\rho$", "rhou": r"$\rho u$", "rhov": r"$\rho v$", "rhoE": r"$\rho E$"}


def plot_family(report, family, path):
    meshes = family["meshes"]
    h = [m["h"] for m in meshes]
    fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=120)
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    for var, colour in zip(VARIABLES, colours):
        l2 = [m["errors"][var]["L2"] for m in meshes]
        linf = [m["errors"][var]["Linf"] for m in meshes]
        last = meshes[-1].get("orders", {}).get(var, {}).get("L2")
        label = LABELS[var] + " L2" + (f" (order {last:.2f})" if last is not None else "")
        ax.loglog(h, [e / l2[0] for e in l2], "o-", color=colour, label=label)
        ax.loglog(h, [e / l2[0] for e in linf], "s--", color=colour, alpha=0.6, markersize=4,
                  label=LABELS[var] + r" L$\infty$")
    order = report["order"]
    for p, style in ((1, ":"), (2, "-.")):
        if p > order:
            continue
        ax.loglog(h, [(x / h[0]) ** p for x in h], "k" + style, linewidth=1, label=f"slope {p}")
    ax.set_xlabel("h = sqrt(area / cells)")
    ax.set_ylabel("error / L2 error on the coarsest mesh")
    lim = "limiter on" if report["limiter"] else "limiter off"
    ax.set_title(f"MMS {report['solution']}, {family['name']}: order {order}, "
                 f"{report['flux']}, {lim}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp)
    plt.close(fig)
    os.replace(tmp, path)


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        report = json.load(f)
    outdir = sys.argv[2] if len(sys.argv) == 3 else os.path.dirname(os.path.abspath(sys.argv[1]))
    for family in report["families"]:
        if len(family["meshes"]) < 2:
            continue
        path = os.path.join(outdir, family["name"] + ".png")
        plot_family(report, family, path)
        print(path)


if __name__ == "__main__":
    main()
