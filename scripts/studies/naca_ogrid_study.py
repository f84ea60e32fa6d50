#!/usr/bin/python3
"""Grid-convergence study of NACA 0012 at M 0.5 and M 0.8, alpha 1.25 deg, on O-grids (issue 6).

Usage:
  /usr/bin/python3 scripts/studies/naca_ogrid_study.py WORK [--hymesh build/app/hymesh]
      [--levels 64,128,256,512] [--radius 150] [--iterations 800] [--threads 1]
      [--airfoil naca0012_sharp|naca0012_blunt] [--machs 05,08]
      [--doc docs/verification/ogrid_study.md] [--no-run]

For each Mach number and level N it writes WORK/mMM_nN.toml (the case's flow_m05.toml /
flow_m08.toml with the blunt-trailing-edge airfoil, points_per_side = radial_cells = N, the far
field at --radius chords and the iteration limit raised) and runs `hymesh solve` into
WORK/out_mMM_nN, unless that directory already holds a report.json (so an interrupted study
resumes, and the table can be rebuilt from finished runs). Each level doubles the cells in both
directions: refinement ratio 2.

Richardson, from the three finest levels of each quantity: observed order
p = log2((f1 - f2) / (f2 - f3)) and estimate f* = f3 + (f3 - f2) / (2^p - 1). When the three do
not converge monotonically (the differences change sign) no estimate is given.

Writes the markdown table to --doc and a plot of CL and CD against 1/N beside it.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

# The O-grid generator's two NACA 0012 closures (solver/src/flow_config.cpp).
AIRFOILS = {
    "naca0012_sharp": "Sharp trailing edge (TMR closure, as Vassberg and Jameson close it)",
    "naca0012_blunt": "Blunt trailing edge (standard formula, coefficient -0.1015)",
}
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PUBLISHED = {"05": {"cl": 0.1798, "cd": 0.0}, "08": {"cl": 0.348, "cd": 0.022}}


def unfinished(log):
    """What a level without a report.json did: not run, or (its log's last progress line) where it
    ended, stopped or failed before the solver wrote its report."""
    if not os.path.exists(log):
        return "not run"
    last = None
    with open(log) as f:
        for line in f:
            m = re.match(r"iter\s+(\d+)\s+residual\s+\S+\s+drop\s+([-\d.]+)", line.strip())
            if m:
                last = m
    if last is None:
        return "no report (see its log)"
    return f"no report: its log ends at iteration {last.group(1)}, {float(last.group(2)):.2f} orders down"


def case_text(mach, level, radius, iterations, airfoil, preconditioner):
    path = os.path.join(ROOT, "cases", "naca0012", f"flow_m{mach}.toml")
    with open(path) as f:
        text = f.read()
    subs = [
        (r'airfoil = "[a-z0-9_]+"', f'airfoil = "{airfoil}"'),
        (r"points_per_side = \d+", f"points_per_side = {level}"),
        (r"radial_cells = \d+", f"radial_cells = {level}"),
        (r"farfield_radius = [0-9.]+", f"farfield_radius = {radius:.1f}"),
        (r"iterations = \d+", f"iterations = {iterations}"),
    ]
    if preconditioner:
        subs.append((r"\ntolerance = ([0-9.]+)", f'\ntolerance = \\1\npreconditioner = "{preconditioner}"'))
    for pattern, repl in subs:
        text, n = re.subn(pattern, repl, text)
        if n != 1:
            sys.exit(f"{path}: expected one line matching {pattern!r}, found {n}")
    return text


def richardson(values):
    """Observed order and estimate from the three finest values, or None if not monotone."""
    if len(values) < 3:
        return None
    f1, f2, f3 = values[-3:]
    d1, d2 = f1 - f2, f2 - f3
    if d1 == 0 or d2 == 0 or (d1 > 0) != (d2 > 0):
        return None
    p = math.log2(d1 / d2)
    if p <= 0:
        return None
    return p, f3 + (f3 - f2) / (2.0**p - 1.0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("work")
    ap.add_argument("--hymesh", default=os.path.join(ROOT, "build", "app", "hymesh"))
    ap.add_argument("--levels", default="64,128,256,512")
    ap.add_argument("--radius", type=float, default=150.0)
    ap.add_argument("--iterations", type=int, default=800)
    ap.add_argument("--threads", default="1")
    ap.add_argument("--airfoil", default="naca0012_sharp", choices=AIRFOILS.keys())
    ap.add_argument("--machs", default="05,08", help="comma list of 05 and/or 08")
    ap.add_argument("--no-run", action="store_true",
                    help="only tabulate the runs already in WORK (missing ones are listed)")
    ap.add_argument("--preconditioner", default="",
                    help="the flow's preconditioner (ilu, mg, ...; default: the flow file's)")
    ap.add_argument("--doc", default=os.path.join(ROOT, "docs", "verification", "ogrid_study.md"))
    args = ap.parse_args()
    levels = [int(x) for x in args.levels.split(",")]
    machs = [m for m in args.machs.split(",") if m]
    if any(m not in PUBLISHED for m in machs):
        sys.exit(f"--machs {args.machs}: use 05 and/or 08")
    os.makedirs(args.work, exist_ok=True)

    results = {}
    for mach in machs:
        for level in levels:
            name = f"m{mach}_n{level}"
            out = os.path.join(args.work, f"out_{name}")
            report = os.path.join(out, "report.json")
            if not os.path.exists(report) and args.no_run:
                continue
            if not os.path.exists(report):
                toml = os.path.join(args.work, f"{name}.toml")
                with open(toml, "w") as f:
                    f.write(case_text(mach, level, args.radius, args.iterations, args.airfoil,
                                      args.preconditioner))
                env = dict(os.environ, OMP_NUM_THREADS=args.threads)
                print(f"solving {name} ...", flush=True)
                with open(os.path.join(args.work, f"log_{name}.txt"), "w") as log:
                    rc = subprocess.call([args.hymesh, "solve", toml, "-o", out], env=env,
                                         stdout=log, stderr=subprocess.STDOUT)
                if rc != 0 or not os.path.exists(report):
                    print(f"  {name}: hymesh solve failed (exit {rc}); see the log", flush=True)
                    continue
            with open(report) as f:
                results[(mach, level)] = json.load(f)

    lines = [
        "# NACA 0012 grid convergence on O-grids",
        "",
        f"Written by `scripts/studies/naca_ogrid_study.py` (do not edit by hand). {AIRFOILS[args.airfoil]},",
        f"far field at {args.radius:g} chords without the point-vortex correction, Roe, second "
        "order, Venkatakrishnan limiter,",
        "Newton-Krylov from free stream with `cases/naca0012/flow_m05.toml` / `flow_m08.toml`"
        + (f" and `preconditioner = \"{args.preconditioner}\"`" if args.preconditioner else "")
        + "; N intervals per surface and N radial cells",
        "(2N x N quads sharp, (2N + 1) x N blunt: its loop's 2N + 1 wall points include the base), one thread per run.",
        "Far-field points evenly spaced in angle by wall-point index (`mesher/include/hymesh/mesh_generators.hpp`; the",
        "cells more than 2 chords from mid-chord stay within 4.1:1 at N 64-512, where spreading them by arc length made 404:1 and 858:1 at N 256 and 512).",
        "",
        "A run marked \"(restarted)\" continued from an earlier solution (its iterations, orders and",
        "seconds are its own).",
        "",
        "| M | N | cells | iterations | orders | converged | GMRES iterations | solve s | CL | CD |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for mach in machs:
        for level in levels:
            r = results.get((mach, level))
            if r is None:
                lines.append(f"| 0.{mach[1]} | {level} | {(2 * level + (args.airfoil == 'naca0012_blunt')) * level:,} | "
                             f"{unfinished(os.path.join(args.work, f'log_m{mach}_n{level}.txt'))} | | | | | | |")
                continue
            if r.get("diverged"):
                lines.append(f"| 0.{mach[1]} | {level} | {r['cells']:,} | diverged: {r['message']} "
                             f"(CL {r['cl']:.5f} at that point) | | | | | | |")
                continue
            # A run restarted from an earlier solution (solver/README.md says which and why)
            # counts only its own iterations, time and orders.
            its = f"{r['iterations']} (restarted)" if r.get("restart") else f"{r['iterations']}"
            lines.append(
                f"| 0.{mach[1]} | {level} | {r['cells']:,} | {its} | "
                f"{r['residual_drop_orders']:.2f} | {'yes' if r['converged'] else '**no**'} | "
                f"{r.get('linear_iterations', 0):,} | {r['time_s']:.1f} | {r['cl']:.5f} | {r['cd']:.6f} |")
    lines += [
        "",
        "Richardson extrapolation from the three finest levels (refinement ratio 2):",
        "",
        "| M | quantity | finest value | p | estimate | finest vs estimate | published "
        "(Vassberg and Jameson 2010, sharp TE, ~150 chords) | finest vs published |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for mach in machs:
        for q in ("cl", "cd"):
            vals = [results[(mach, n)][q] for n in levels if (mach, n) in results
                    and results[(mach, n)].get("converged", True)]
            if not vals:
                continue
            est = richardson(vals)
            if len(vals) < 3:
                why = "fewer than 3 levels"
            elif (vals[-3] - vals[-2] > 0) == (vals[-2] - vals[-1] > 0):
                why = "differences grow"
            else:
                why = "not monotone"
            pub = PUBLISHED[mach][q]
            vs_pub = f"{100 * (vals[-1] - pub) / pub:+.2f} %" if pub else f"{vals[-1]:.6f} (exact 0)"
            # Without an observed order, or with one below 1, what the two finest give for an
            # assumed order, as a band (p = 1: first order at the shocks; p = 2: the scheme's
            # order), never as "the" estimate.
            assumed = ""
            if len(vals) >= 2 and (est is None or est[0] < 1.0):
                band = [vals[-1] + (vals[-1] - vals[-2]) / (2.0 ** p - 1.0) for p in (1, 2)]
                assumed = f"; assumed p = 1 / 2 from the two finest: {band[0]:.5f} / {band[1]:.5f}"
            if est is None:
                lines.append(f"| 0.{mach[1]} | {q.upper()} | {vals[-1]:.5f} | {why}{assumed} | - "
                             f"| - | {pub} | {vs_pub} |")
            else:
                p, f = est
                rel = f"{100 * (vals[-1] - f) / f:+.2f} %" if f else "-"
                # A second-order scheme with a shock converges at first order at best; an observed
                # order far below 1 says the meshes are not in the asymptotic range.
                flag = (" (p < 1: not asymptotic, unreliable)" if p < 1.0 else
                        " (above the scheme's order 2: not asymptotic)" if p > 2.5 else "")
                lines.append(f"| 0.{mach[1]} | {q.upper()} | {vals[-1]:.5f} | {p:.2f}{flag}{assumed} | {f:.5f} "
                             f"| {rel} | {pub} | {vs_pub} |")
    os.makedirs(os.path.dirname(args.doc), exist_ok=True)
    png = os.path.splitext(args.doc)[0] + ".png"
    lines += ["", f"![CL and CD against 1/N]({os.path.basename(png)})", ""]
    tmp = args.doc + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, args.doc)

    fig, axes = plt.subplots(2, len(machs), figsize=(5 * len(machs), 7), squeeze=False)
    for col, mach in enumerate(machs):
        for row, q in enumerate(("cl", "cd")):
            ax = axes[row][col]
            pts = [(1.0 / n, results[(mach, n)][q]) for n in levels if (mach, n) in results
                   and results[(mach, n)].get("converged", True)]
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label="O-grids")
                est = richardson([p[1] for p in pts])
                if est is not None:
                    ax.plot([0.0], [est[1]], "s", color="C3",
                            label=f"Richardson (p = {est[0]:.2f})")
            ax.axhline(PUBLISHED[mach][q], color="k", ls="--", lw=0.8, label="published")
            ax.set_xlabel("1/N")
            ax.set_ylabel(q.upper())
            ax.set_title(f"M 0.{mach[1]}: {q.upper()}")
            ax.set_xlim(left=0)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png + ".tmp.png", dpi=110)
    os.replace(png + ".tmp.png", png)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
