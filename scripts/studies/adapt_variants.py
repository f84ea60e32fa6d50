#!/usr/bin/python3
"""The same adaptation loop in variants side by side (issue 8's Show items):

  split-tree anisotropy:   --variant ar1="--aspect-ratio-limit 1" --variant ar4="--aspect-ratio-limit 4"
  triangles vs polygons:   --variant polygon="--output-form polygon" --variant triangles="--output-form triangles"

Usage:
  /usr/bin/python3 scripts/studies/adapt_variants.py CASE OUT --variant NAME="ARGS" ... [--common "ARGS"]
      [--hymesh build/app/hymesh] [--reference DRAG_STUDY.json]

Runs `hymesh adapt CASE -o OUT/NAME ARGS COMMON` for each variant whose OUT/NAME/report.json is
missing (a variant may instead point at a finished loop: NAME=@DIR), then tabulates per cycle:
cells, CL, CD, iterations, residual drop, converged, solve time and cycle time; for
cases/naca0012 with --reference DRAG_STUDY.json (scripts/studies/adapt_drag_study.py) also the CL and CD
errors against its Richardson CL* and CD*; for cases/ramp30 the shock angle, p2/p1 and the shock
thickness in cells of scripts/studies/adapt_ramp_shock.py with their errors against oblique-shock
theory. Writes OUT/variants.json, OUT/variants.md and OUT/variants.png.
"""
import argparse
import json
import os
import shlex
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import adapt_ramp_shock  # noqa: E402
from adapt_drag_study import cycles_of  # noqa: E402


def run_variant(case, out, name, extra, common="", hymesh="build/app/hymesh", run=True):
    """The folder of variant NAME: OUT/NAME, run with `hymesh adapt CASE EXTRA COMMON` unless its
    report.json says it finished (or `run` is false), or the finished loop DIR that EXTRA = "@DIR" names."""
    if extra.startswith("@"):  # a loop that ran elsewhere
        return extra[1:]
    d = os.path.join(out, name)
    rp = os.path.join(d, "report.json")
    # A stopped loop's report.json says "finished": false; it goes on with --resume, which checks
    # that the settings are the stopped run's.
    finished = os.path.exists(rp) and json.load(open(rp)).get("finished", True)
    if not finished and run:
        cmd = ([hymesh, "adapt", case, "-o", d] + shlex.split(extra) + shlex.split(common)
               + (["--resume"] if os.path.exists(rp) else []))
        print("+", " ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)
    return d


SHOCK_ARGS = argparse.Namespace(mach=3.0, y_lo=0.15, y_hi=0.7, x_lo=0.6, x_hi=0.95)


def variant_rows(d, ramp):
    """One row per cycle: cells, forces, the solve's iterations and convergence, times; on ramp30
    also the shock of adapt_ramp_shock.py."""
    rows = []
    for c in cycles_of(d):
        row = {k: c[k] for k in ("cycle", "cells", "cl", "cd", "iterations", "converged", "time_s",
                                 "residual_drop_orders")}
        row["solve_s"] = c["stage_time_s"]["solve"]
        if ramp:
            row.update(adapt_ramp_shock.measure(os.path.join(d, f"cycle-{c['cycle']}"), SHOCK_ARGS))
        rows.append(row)
    return rows


def reference_from_study(path):
    """CD* (and CL*, else the finest uniform level's CL) of a drag_study.json, or None when its
    uniform CD had no Richardson limit."""
    r = json.load(open(path))
    if not r.get("richardson_cd"):
        return None
    cl_ref = (r["richardson_cl"]["limit"] if r.get("richardson_cl")
              else max(r["uniform"], key=lambda u: u["cells"])["cl"])
    return {"cd": r["richardson_cd"]["limit"], "cl": cl_ref, "source": path,
            "cl_kind": "CL*" if r.get("richardson_cl") else "CL of the finest uniform level"}


def add_errors(table, ref):
    """CD error in counts (and CL error when the reference has a CL) on every row."""
    for t in table.values():
        for row in t["cycles"]:
            row["cd_error_counts"] = (row["cd"] - ref["cd"]) / 1e-4
            if ref.get("cl") is not None:
                row["cl_error"] = row["cl"] - ref["cl"]


def table_lines(table, ramp, ref=None):
    """The per-cycle table (markdown lines) of every variant."""
    lines = []
    if ramp:
        lines.append("| variant | cycle | cells | shock angle (deg) | error | p2/p1 | error % | thickness (cells) "
                     "| iterations | converged | solve s | cycle s |")
        lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for name, t in table.items():
            for r in t["cycles"]:
                lines.append(f"| {name} | {r['cycle']} | {r['cells']} | {r.get('shock_angle_deg', float('nan')):.3f} "
                             f"| {r.get('shock_angle_error_deg', float('nan')):+.3f} | {r.get('p2_p1', float('nan')):.3f} "
                             f"| {r.get('p2_p1_error_percent', float('nan')):+.2f} "
                             f"| {r.get('shock_thickness_cells', float('nan')):.2f} | {r['iterations']} "
                             f"| {r['converged']} | {r['solve_s']:.1f} | {r['time_s']:.1f} |")
        return lines
    lines.append("| variant | cycle | cells | CL | CL error | CD | CD error (counts) | iterations "
                 "| residual drop | converged | solve s | cycle s |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, t in table.items():
        for r in t["cycles"]:
            cle = f"{r['cl_error']:+.5f}" if "cl_error" in r else "-"
            cde = f"{r['cd_error_counts']:+.2f}" if "cd_error_counts" in r else "-"
            lines.append(f"| {name} | {r['cycle']} | {r['cells']} | {r['cl']:.5f} | {cle} | {r['cd']:.6f} "
                         f"| {cde} | {r['iterations']} | {r['residual_drop_orders']:.1f} | {r['converged']} "
                         f"| {r['solve_s']:.1f} | {r['time_s']:.1f} |")
    if ref:
        lines.append("")
        lines.append(f"Errors against CD* = {ref['cd']:.6f}"
                     + (f" and {ref['cl_kind']} {ref['cl']:.5f}" if ref.get("cl") is not None else "")
                     + f" ({ref['source']}).")
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("out")
    ap.add_argument("--variant", action="append", required=True, help='NAME="extra hymesh adapt args"')
    ap.add_argument("--common", default="", help="arguments for every variant")
    ap.add_argument("--hymesh", default="build/app/hymesh")
    ap.add_argument("--no-run", action="store_true", help="only tabulate what is there")
    ap.add_argument("--reference", help="drag_study.json: errors against its Richardson CL*, CD*")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    ramp = os.path.basename(os.path.normpath(a.case)) == "ramp30"
    table = {}
    for v in a.variant:
        name, _, extra = v.partition("=")
        d = run_variant(a.case, a.out, name, extra, a.common, a.hymesh, run=not a.no_run)
        table[name] = {"args": "" if extra.startswith("@") else extra, "cycles": variant_rows(d, ramp)}
    ref = reference_from_study(a.reference) if a.reference else None
    if ref:
        add_errors(table, ref)
    with open(os.path.join(a.out, "variants.json"), "w") as f:
        json.dump(table, f, indent=2)

    lines = table_lines(table, ramp, ref)
    text = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "variants.md"), "w") as f:
        f.write(text)
    print(text)

    fig, ax = plt.subplots(1, 2 if ramp else 1, figsize=(11 if ramp else 6, 4.5), squeeze=False)
    for name, t in table.items():
        cells = [r["cells"] for r in t["cycles"]]
        if ramp:
            ax[0][0].semilogx(cells, [abs(r.get("shock_angle_error_deg", float("nan"))) for r in t["cycles"]],
                              "o-", label=name)
            ax[0][1].semilogx(cells, [abs(r.get("p2_p1_error_percent", float("nan"))) for r in t["cycles"]],
                              "o-", label=name)
        elif ref:
            ax[0][0].loglog(cells, [max(abs(r["cd_error_counts"]) * 1e-4, 1e-7) for r in t["cycles"]], "o-",
                            label=name)
        else:
            ax[0][0].semilogx(cells, [r["cd"] for r in t["cycles"]], "o-", label=name)
    if ramp:
        ax[0][0].set_ylabel("|shock angle error| (deg)")
        ax[0][1].set_ylabel("|p2/p1 error| (%)")
        ax[0][1].set_xlabel("cells")
        ax[0][1].legend()
    elif ref:
        ax[0][0].axhline(1e-4, color="k", ls=":", lw=0.8, label="one count")
        ax[0][0].set_ylabel("|CD - CD*|")
    else:
        ax[0][0].set_ylabel("CD")
    ax[0][0].set_xlabel("cells")
    ax[0][0].legend()
    fig.suptitle(f"{a.case}: adaptation variants")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "variants.png"), dpi=120)


if __name__ == "__main__":
    main()
